# G2DP-dagger: the same denoiser without histories (current neighbour states only).
train_suite: data/suites/train
val_suite: data/suites/val
output_dir: checkpoints/denoiser_dagger
epochs: 8
batch_size: 128
seed: 3407
threads: 2
frame_stride: 2
time_budget_s: 6600
model:
  features:
    neighbour_history: false
