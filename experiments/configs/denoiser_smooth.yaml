# g2dp train denoiser --config experiments/configs/denoiser_smooth.yaml [key=value ...]
# The shipped G2DP denoiser's recipe (experiments/configs/denoiser.yaml: same model, data,
# schedule and seed) with the second-difference term in the training loss (smoothness_weight,
# diffusion/denoiser_trainer.h): the per-token read-out leaves the poses on either side of a token
# boundary untied, and sampled plans jump in speed there (docs/recorded_data.md, "The DiT's token
# boundaries"). w = 100 was fixed before the run, not tuned: at the jumps measured on `tune`
# (0.164 m at the boundaries, 0.011 m inside) the term starts at about 40 % of the position loss
# of a converged model, and a smooth error costs nothing. Planners load it with
# `planner.model=smooth`.
train_suite: data/suites/train
val_suite: data/suites/val
output_dir: checkpoints/denoiser_smooth
epochs: 8
batch_size: 128
learning_rate: 5.0e-4
weight_decay: 1.0e-2
warmup_steps: 200
lr_schedule: cosine    # after warm-up; constant until lr_decay_from_epoch
lr_decay_from_epoch: 0
min_lr_fraction: 0.05
grad_clip: 5.0
smoothness_weight: 100.0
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
    ego_dynamics: false
    future_poses: 30
augmentation:
  probability: 0.5
  min_speed: 2.0
  max_lateral: 0.75
  max_yaw: 0.35
