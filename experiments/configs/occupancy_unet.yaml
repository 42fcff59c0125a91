# The occupancy U-Net shipped in checkpoints/occupancy_unet (`g2dp train occupancy --config
# experiments/configs/occupancy_unet.yaml`). Grid: 200 x 200 at 0.5 m (100 m x 100 m around the
# ego), the default for 2 CPU cores; the paper's grid is 400 x 400 at 0.25 m.
# unet.cv_prior: the network also sees the constant_velocity slices and predicts a correction of
# their logits (zero-initialised, so training starts at constant_velocity quality).
model:
  raster:
    grid: {size_x: 200, size_y: 200, resolution: 0.5, origin_x: -50.0, origin_y: -50.0}
    history_frames: 5
    history_stride: 5
  num_slices: 30
  slice_dt: 0.1
  unet: {base_channels: 8, levels: 2, input_skip: true, prior: 0.01, cv_prior: true}
train:
  train_suite: data/suites/train
  val_suite: data/suites/val
  output: checkpoints/occupancy_unet
  epochs: 8
  steps_per_epoch: 0
  batch_size: 4
  learning_rate: 0.002
  focal_alpha: 0.5
  focal_gamma: 2.0
  frame_stride: 10
  max_val_samples: 64
  log_every: 10
  threads: 2
  seed: 0
