model:
  hidden: 128
  heads: 4
  encoder_layers: 1
  decoder_layers: 2
  mlp_ratio: 4
  poses_per_token: 5
  features:
    num_neighbours: 32
    max_vulnerable: 10
    neighbour_history: true
    history_frames: 21
    num_static: 5
    num_lanes: 70
    lane_points: 20
    num_route_lanes: 25
    map_radius: 100
    lane_behind: 20
    lane_ahead: 60
    ego_dynamics: true
    future_poses: 30
augmentation:
  probability: 0.5
  min_speed: 2
  max_lateral: 0.75
  max_yaw: 0.34999999999999998
  max_speed_change: 1
  blend_poses: 20
sampler:
  num_steps: 10
  order: 2
  t_start: 1
  t_end: 0.001
  denoise_to_zero: true
  initial_noise_scale: 0.5
  schedule:
    beta_min: 0.10000000000000001
    beta_max: 20
train_suite: data/suites/train_dr
val_suite: data/suites/val
output_dir: runs/train/denoiser_dr_dynamics
epochs: 8
batch_size: 128
learning_rate: 0.00050000000000000001
weight_decay: 0.01
warmup_steps: 200
lr_schedule: cosine
lr_decay_from_epoch: 0
min_lr_fraction: 0.050000000000000003
grad_clip: 5
ema_decay: 0.999
ema_warmup: true
seed: 3407
threads: 2
frame_stride: 2
max_val_samples: 256
log_every: 50
time_budget_s: 6600
