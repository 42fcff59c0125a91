// Trains the denoiser on expert logs (paper III.D / reference_planners.md 2.1 and 2.7): every
// usable frame of every scenario of the train suite, with state-perturbation augmentation; x_t =
// alpha_t x0 + sigma_t z on the future poses only (pose 0 clean), t ~ U[1e-3, 1]; loss = mean over
// future poses and the 4 channels of (x0_hat - x0)^2 (and, with smoothness_weight w > 0, w times
// the squared error of the second differences over the poses, in training only); AdamW with linear
// warm-up, then a constant rate or a cosine decay (LearningRateAt), gradient-norm clipping and an
// EMA of the weights. After every epoch the EMA model is validated on the val suite (loss and
// open-loop ADE / FDE in metres of the sampled plan against the expert) and saved; training resumes
// from the last finished epoch. Data parallel: with `threads` = n > 1 every batch is cut into n
// contiguous shards, each built and run forward and backward on its own replica of the network in
// its own thread (one LibTorch and one BLAS thread each); the shards' losses are sum((x0_hat -
// x0)^2) / (batch elements), so their gradients add up, in shard order, to the whole batch's. t and
// the noise are drawn for the whole batch first: every thread count follows the same loss curve up
// to float rounding. Deterministic for a given seed and thread count.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "diffusion/denoiser_net.h"
#include "diffusion/dpm_solver.h"
#include "diffusion/expert_samples.h"
#include "diffusion/open_loop_eval.h"

namespace g2dp {

struct DenoiserTrainerOptions {
  DenoiserNetOptions model;
  AugmentationOptions augmentation;
  DpmSolverOptions sampler;  // validation sampling
  std::string train_suite = "data/suites/train";
  std::string val_suite = "data/suites/val";
  std::string output_dir = "checkpoints/denoiser";
  int epochs = 8;
  int batch_size = 128;
  double learning_rate = 5e-4;
  double weight_decay = 1e-2;
  int warmup_steps = 200;
  std::string lr_schedule = "cosine";  // "constant" or "cosine"
  int lr_decay_from_epoch = 0;         // cosine: constant rate before this epoch, then decay
  double min_lr_fraction = 0.05;       // cosine: rate at the end of the last epoch / learning_rate
  double grad_clip = 5.0;
  // Weight w of the second-difference term of the training loss (SecondDifferenceError); 0: off.
  double smoothness_weight = 0.0;
  double ema_decay = 0.999;
  bool ema_warmup = true;  // d_k = min(ema_decay, (1 + k) / (10 + k)); false: d_k = ema_decay
  int seed = 3407;
  int threads = 2;
  int frame_stride = 1;        // use every k-th frame of each log
  int max_val_samples = 256;   // val samples for loss / ADE / FDE (evenly spread)
  int log_every = 50;          // steps between progress lines
  double time_budget_s = 0.0;  // stop after the epoch that passes it (0 = none)

  template <typename V>
  void Visit(V& v) {
    v("model", model, "network");
    v("augmentation", augmentation, "state perturbation");
    v("sampler", sampler, "sampler used for validation ADE / FDE");
    v("train_suite", train_suite, "folder or index of the training scenarios");
    v("val_suite", val_suite, "folder or index of the validation scenarios");
    v("output_dir", output_dir, "checkpoint directory");
    v("epochs", epochs, "passes over the training samples");
    v("batch_size", batch_size, "samples per step");
    v("learning_rate", learning_rate, "AdamW learning rate after warm-up");
    v("weight_decay", weight_decay, "AdamW weight decay");
    v("warmup_steps", warmup_steps, "linear warm-up from 0.1 x learning_rate");
    v("lr_schedule", lr_schedule, "after warm-up: constant | cosine");
    v("lr_decay_from_epoch", lr_decay_from_epoch, "cosine: epoch where the decay starts");
    v("min_lr_fraction", min_lr_fraction, "cosine: final rate / learning_rate");
    v("grad_clip", grad_clip, "max gradient norm");
    v("smoothness_weight", smoothness_weight,
      "training loss + w sum (D2 x0_hat - D2 x0)^2, D2 over the poses (0: off)");
    v("ema_decay", ema_decay, "EMA decay of the weights");
    v("ema_warmup", ema_warmup, "warm the decay up as min(d, (1 + k) / (10 + k)) at step k");
    v("seed", seed, "seed for shuffling, augmentation, t and noise");
    v("threads", threads, "data-parallel shards of every batch, one thread each");
    v("frame_stride", frame_stride, "use every k-th frame of each log");
    v("max_val_samples", max_val_samples, "validation samples per epoch");
    v("log_every", log_every, "steps between progress lines");
    v("time_budget_s", time_budget_s, "stop after the epoch that exceeds this (0 = none)");
  }
  bool IsValid(std::string* error) const;
};

// sum over the batch and the 4 channels of (D2 x0_hat - D2 x0)^2, where D2 x_i = x_{i+1} - 2 x_i +
// x_{i-1} over the poses (pose 0, the clean current state, included): the error of the plan's
// accelerations. The DiT reads each token's poses out on their own (denoiser_net.h), and the
// position loss alone leaves the poses on either side of a token boundary untied, so sampled
// plans jump in speed there (docs/recorded_data.md, "The DiT's token boundaries"); this term ties
// them. x0_hat and x0 are [B, P, 4].
torch::Tensor SecondDifferenceError(const torch::Tensor& x0_hat, const torch::Tensor& x0);

// The rate at optimiser step `step` (0-based, counted over all epochs) with `steps_per_epoch`
// steps an epoch: lr0 (0.1 + 0.9 min(1, step / warmup_steps)) d(p), p = step / steps_per_epoch
// the epoch progress, e0 = lr_decay_from_epoch, E = epochs; d = 1 for "constant" or p <= e0, else
// d = f + (1 - f) (1 + cos(pi min(1, (p - e0) / (E - e0)))) / 2 with f = min_lr_fraction.
double LearningRateAt(const DenoiserTrainerOptions& options, int64_t step, int steps_per_epoch);

struct EpochMetrics {
  int epoch = 0;
  double train_loss = 0.0;
  double val_loss = 0.0;
  double val_ade = 0.0;  // m
  double val_fde = 0.0;  // m
  double samples_per_second = 0.0;
  double wall_s = 0.0;  // since the start of training (including resumed time)
};

class DenoiserTrainer {
 public:
  // Scenarios are given directly (tests) or read from the suites by Run's caller.
  DenoiserTrainer(const DenoiserTrainerOptions& options, std::vector<Scenario> train,
                  std::vector<Scenario> val);

  // Trains (resuming from output_dir when it holds a trainer state), writing model.pt / .yaml,
  // loss.csv, val.csv, state files and metrics.json. Returns the metrics of every epoch run.
  std::vector<EpochMetrics> Run(const std::string& resolved_config_yaml = "");
  // One optimisation step on the given sample indices; returns the batch loss (tests).
  double Step(const std::vector<int>& indices, std::uint64_t step_seed);
  // Validation loss, ADE and FDE of `net` on the val samples.
  EpochMetrics Validate(DenoiserNet& net);

  int num_train_samples() const { return static_cast<int>(train_index_.size()); }
  // ceil(train samples / batch size): the last batch of an epoch may be short.
  int steps_per_epoch() const {
    return (num_train_samples() + options_.batch_size - 1) / options_.batch_size;
  }
  DenoiserNet& net() { return net_; }
  DenoiserNet& ema() { return ema_; }

  // Loads every scenario of a suite (folder or index), throwing naming the suite when empty.
  static std::vector<Scenario> LoadSuite(const std::string& suite);

 private:
  using SampleRef = LoggedFrame;
  struct Batch {
    SceneFeatures features;
    torch::Tensor x0;  // [B, P, 4] normalised target
  };
  // The diffusion times t [B] and the noise z [B, P - 1, 4] of one batch, from `seed`.
  struct Noise {
    torch::Tensor t, z;
  };
  // A data-parallel shard's own network replica and feature builder (shards 1 .. threads - 1).
  struct Replica {
    DenoiserNet net;
    FeatureBuilder features;
  };
  Batch MakeBatch(FeatureBuilder& features, const std::vector<Scenario>& scenarios,
                  const std::vector<SampleRef>& index, const std::vector<int>& indices,
                  std::uint64_t seed, bool augment);
  Noise DrawNoise(int64_t batch, std::uint64_t seed) const;
  // sum over the batch's future poses and channels of (x0_hat - x0)^2, x_t from `noise`, plus
  // smoothness_weight x SecondDifferenceError.
  torch::Tensor SquaredError(DenoiserNet& net, const Batch& batch, const Noise& noise,
                             double smoothness_weight);
  // The mean squared error of `batch` (validation).
  torch::Tensor Loss(DenoiserNet& net, const Batch& batch, std::uint64_t seed);
  // Forward and backward of the training batch `indices`, cut into shards run in parallel;
  // leaves the batch's gradient in net_ and returns its loss.
  double ShardedBackward(const std::vector<int>& indices, std::uint64_t seed);
  // Shard k of `shards`: its part of the batch forward and backward on its network; returns its
  // share of the batch loss.
  double ShardLoss(int k, int shards, const std::vector<int>& indices, std::uint64_t seed,
                   const Noise& noise);
  // Adds the gradients of replicas 1 .. shards - 1 to net_'s, in shard order.
  void AddReplicaGradients(int shards);
  void UpdateEma();

  DenoiserTrainerOptions options_;
  std::vector<Scenario> train_, val_;
  std::vector<SampleRef> train_index_, val_index_;
  DenoiserNet net_, ema_;
  std::vector<Replica> replicas_;
  std::unique_ptr<torch::optim::AdamW> optimizer_;
  FeatureBuilder features_;
  NoiseSchedule schedule_;
  int64_t step_ = 0;
};

}  // namespace g2dp
