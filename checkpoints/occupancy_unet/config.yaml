model:
  raster:
    grid:
      size_x: 200
      size_y: 200
      resolution: 0.5
      origin_x: -50
      origin_y: -50
    history_frames: 5
    history_stride: 5
    shift_bits: 3
    line_width: 0
  num_slices: 30
  slice_dt: 0.10000000000000001
  unet:
    base_channels: 8
    levels: 2
    input_skip: true
    prior: 0.01
    cv_prior: true
train:
  train_suite: data/suites/train
  val_suite: data/suites/val
  output: checkpoints/occupancy_unet
  epochs: 5
  steps_per_epoch: 600
  batch_size: 4
  learning_rate: 0.002
  weight_decay: 0
  focal_alpha: 0.5
  focal_gamma: 2
  frame_stride: 10
  max_scenarios: 0
  max_val_samples: 64
  log_every: 10
  threads: 1
  seed: 0
