# g2dp train denoiser --config experiments/configs/denoiser_close.yaml [key=value ...]
# G2DP-smooth's recipe (experiments/configs/denoiser_smooth.yaml: same model, loss, schedule and
# seed) trained on `train_close` instead of `train`: the train recipe with close, dense traffic
# (scenarios/suites.cc; headways of traffic and expert drawn from U[0.6, 2.0] s, up to 2.5 times
# the traffic). On the recorded suites the drivers follow at a median 1.1-1.4 s, 26-47 % under
# 1 s, against 3 % under 1 s in `train`, and the model reads a close lead at speed as a queue: its
# first plan on US-101 starts a median 9.0 m/s below the ego (docs/recorded_data.md, "The
# route's end"). The ranges were set from those measurements before training, not tuned.
# Planners load it with `planner.model=close`.
train_suite: data/suites/train_close
val_suite: data/suites/val
output_dir: checkpoints/denoiser_close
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
