# g2dp train denoiser --config experiments/configs/denoiser_dr_dropout.yaml [key=value ...]
# denoiser_dr_dynamics.yaml with PlanTF's state dropout: in half of the training samples
# (augmentation.dynamics_dropout: 0.5, drawn per sample) the ego's speed and acceleration inputs
# are zeroed. With the inputs always present the model copies the ego's speed instead of reading
# the scene (docs/recorded_data.md, "The plan's speed against the ego's": `tune` NR at-fault
# collisions 11 -> 45 scenes); with them dropped half the time it must also plan from the scene
# alone, while inference always sees them. The rate 0.5 is set here, not tuned on any suite.
# Planners load it with `planner.model=dr_dropout`.
#
# The shipped G2DP denoiser's recipe (experiments/configs/denoiser.yaml: same model, schedule and
# seed) trained on `train_dr`, the train recipe with procedural domain randomisation
# (scenarios/domain_randomization.h: lane widths, traffic density, coarse map polylines, agent
# tracking noise); `g2dp scenarios generate --suite train_dr` writes it. It tests whether a
# training distribution that covers what the recorded maps and tracks show lets the planner
# transfer zero-shot to them (experiments/ablations/domain_randomization.yaml,
# docs/recorded_data.md).
train_suite: data/suites/train_dr
val_suite: data/suites/val
output_dir: checkpoints/denoiser_dr_dropout
epochs: 8
batch_size: 128
learning_rate: 5.0e-4
weight_decay: 1.0e-2
warmup_steps: 200
lr_schedule: cosine    # after warm-up; constant until lr_decay_from_epoch
lr_decay_from_epoch: 0
min_lr_fraction: 0.05
grad_clip: 5.0
ema_decay: 0.999
seed: 3407
threads: 2
frame_stride: 2
max_val_samples: 256
time_budget_s: 6600   # stop after the epoch that passes 1 h 50 min
model:
  hidden: 128
  heads: 4
  encoder_layers: 1
  decoder_layers: 2
  mlp_ratio: 4
  poses_per_token: 5
  features:
    neighbour_history: true
    ego_dynamics: true
    future_poses: 30
augmentation:
  probability: 0.5
  min_speed: 2.0
  max_lateral: 0.75
  max_yaw: 0.35
  dynamics_dropout: 0.5   # share of samples whose speed / acceleration inputs are zeroed
