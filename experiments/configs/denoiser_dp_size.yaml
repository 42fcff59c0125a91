# g2dp train denoiser --config experiments/configs/denoiser_dp_size.yaml [key=value ...]
# The G2DP denoiser at Diffusion Planner's sizes (reference_planners.md; ../shared/peer/README.md):
# hidden 192, 6 heads, 3 encoder and 3 decoder layers, 80 future poses (8 s), one trajectory token
# per 8 poses (10 tokens; Diffusion Planner has one token per agent trajectory). The size study of
# the denoiser compares it with experiments/configs/denoiser.yaml on the same data and schedule;
# `diffusion_bench` (G2DP_BENCH_MODEL=experiments/configs/denoiser_dp_size.yaml) times it.
# On 2 cores an epoch takes about 29 min (143 samples/s), the 8 epochs about 3.8 h: the trainer
# writes its state after every epoch, and the same command resumes from it.
train_suite: data/suites/train
val_suite: data/suites/val
output_dir: checkpoints/denoiser_dp_size
epochs: 8
batch_size: 128
learning_rate: 5.0e-4
weight_decay: 1.0e-2
warmup_steps: 200
lr_schedule: cosine
lr_decay_from_epoch: 0
min_lr_fraction: 0.05
grad_clip: 5.0
ema_decay: 0.999
seed: 3407
threads: 2
frame_stride: 2
max_val_samples: 256
time_budget_s: 0      # no budget: the 8 epochs of the shipped schedule; rerunning resumes
model:
  hidden: 192
  heads: 6
  encoder_layers: 3
  decoder_layers: 3
  mlp_ratio: 4
  poses_per_token: 8
  features:
    neighbour_history: true
    ego_dynamics: false
    future_poses: 80
augmentation:
  probability: 0.5
  min_speed: 2.0
  max_lateral: 0.75
  max_yaw: 0.35
