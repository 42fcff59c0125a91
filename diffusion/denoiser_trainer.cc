#include "diffusion/denoiser_trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "core/blas_threads.h"
#include "core/provenance.h"
#include "core/rng.h"
#include "diffusion/network_denoiser.h"
#include "diffusion/open_loop_eval.h"
#include "scenarios/scenario_io.h"

namespace g2dp {
namespace {

torch::Tensor NormalisedTarget(const Trajectory& target, const Pose2& origin) {
  const EgoCentricStates states = target.ToEgoCentric(origin);
  torch::Tensor out = torch::empty({1, states.rows(), 4}, torch::kFloat32);
  float* p = out.data_ptr<float>();
  for (int r = 0; r < states.rows(); ++r) {
    for (int c = 0; c < 4; ++c) {
      p[r * 4 + c] =
          static_cast<float>((states(r, c) - NormalisedState::kMean[c]) / NormalisedState::kStd[c]);
    }
  }
  return out;
}

void CopyParameters(DenoiserNet& from, DenoiserNet& to) {
  torch::NoGradGuard no_grad;
  auto src = from->parameters();
  auto dst = to->parameters();
  for (size_t i = 0; i < src.size(); ++i) dst[i].copy_(src[i]);
}

}  // namespace

bool DenoiserTrainerOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (epochs < 1 || batch_size < 1 || frame_stride < 1 || threads < 1 || log_every < 1) {
    return fail("epochs, batch_size, frame_stride, threads and log_every must be >= 1");
  }
  if (lr_schedule != "constant" && lr_schedule != "cosine") {
    return fail("lr_schedule must be constant or cosine, got '" + lr_schedule + "'");
  }
  if (lr_decay_from_epoch < 0 || lr_decay_from_epoch >= epochs) {
    return fail("lr_decay_from_epoch must be in [0, epochs), got " +
                std::to_string(lr_decay_from_epoch));
  }
  if (!(min_lr_fraction >= 0.0 && min_lr_fraction <= 1.0)) {
    return fail("min_lr_fraction must be in [0, 1]");
  }
  if (!(learning_rate > 0.0) || weight_decay < 0.0 || !(grad_clip > 0.0) || warmup_steps < 0) {
    return fail("need learning_rate > 0, weight_decay >= 0, grad_clip > 0, warmup_steps >= 0");
  }
  if (!(ema_decay >= 0.0 && ema_decay < 1.0)) return fail("ema_decay must be in [0, 1)");
  if (max_val_samples < 0 || time_budget_s < 0.0) return fail("negative limit");
  if (!(smoothness_weight >= 0.0)) return fail("smoothness_weight must be >= 0");
  return model.IsValid(error) && augmentation.IsValid(error) && sampler.IsValid(error);
}

torch::Tensor SecondDifferenceError(const torch::Tensor& x0_hat, const torch::Tensor& x0) {
  const auto d2 = [](const torch::Tensor& x) {
    const int64_t p = x.size(1);
    return x.slice(1, 2, p) - 2.0 * x.slice(1, 1, p - 1) + x.slice(1, 0, p - 2);
  };
  return (d2(x0_hat) - d2(x0)).square().sum();
}

double LearningRateAt(const DenoiserTrainerOptions& options, int64_t step, int steps_per_epoch) {
  const double warm = options.warmup_steps > 0
                          ? std::min(1.0, static_cast<double>(step) / options.warmup_steps)
                          : 1.0;
  double decay = 1.0;
  const double progress = static_cast<double>(step) / std::max(1, steps_per_epoch);
  const double from = options.lr_decay_from_epoch;
  if (options.lr_schedule == "cosine" && progress > from) {
    const double u = std::min(1.0, (progress - from) / std::max(1e-9, options.epochs - from));
    const double f = options.min_lr_fraction;
    decay = f + (1.0 - f) * 0.5 * (1.0 + std::cos(M_PI * u));
  }
  return options.learning_rate * (0.1 + 0.9 * warm) * decay;
}

std::vector<Scenario> DenoiserTrainer::LoadSuite(const std::string& suite) {
  std::vector<Scenario> scenarios;
  for (const std::string& file : ListSuiteFiles(suite)) scenarios.push_back(ReadScenario(file));
  if (scenarios.empty()) throw std::runtime_error(suite + ": suite holds no scenarios");
  return scenarios;
}

DenoiserTrainer::DenoiserTrainer(const DenoiserTrainerOptions& options, std::vector<Scenario> train,
                                 std::vector<Scenario> val)
    : options_(options),
      train_(std::move(train)),
      val_(std::move(val)),
      net_(nullptr),
      ema_(nullptr),
      features_(options.model.features()),
      schedule_(options.sampler.schedule) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("DenoiserTrainerOptions: " + error);
  torch::set_num_threads(1);  // the parallelism is the shards' (ShardedBackward)
  SetBlasThreads(1);
  torch::manual_seed(options_.seed);
  net_ = DenoiserNet(options_.model);
  ema_ = DenoiserNet(options_.model);
  CopyParameters(net_, ema_);
  for (int k = 1; k < options_.threads; ++k) {
    replicas_.push_back({DenoiserNet(options_.model), FeatureBuilder(options_.model.features())});
  }
  const int future = options_.model.features().future_poses;
  for (int s = 0; s < static_cast<int>(train_.size()); ++s) {
    const std::vector<int> frames = SampleFrames(train_[s], future);
    for (size_t i = 0; i < frames.size(); i += options_.frame_stride) {
      train_index_.push_back({s, frames[i]});
    }
  }
  if (options_.max_val_samples > 0) {
    val_index_ = EvenlySpreadFrames(val_, future, options_.max_val_samples);
  }
  if (train_index_.empty()) throw std::runtime_error("DenoiserTrainer: no training samples");
  optimizer_ = std::make_unique<torch::optim::AdamW>(
      net_->parameters(),
      torch::optim::AdamWOptions(options_.learning_rate).weight_decay(options_.weight_decay));
}

DenoiserTrainer::Batch DenoiserTrainer::MakeBatch(FeatureBuilder& features,
                                                  const std::vector<Scenario>& scenarios,
                                                  const std::vector<SampleRef>& index,
                                                  const std::vector<int>& indices,
                                                  std::uint64_t seed, bool augment) {
  const FeatureOptions& f = options_.model.features();
  std::vector<SceneFeatures> items;
  std::vector<torch::Tensor> targets;
  PlannerInput input;
  for (int i : indices) {
    const Scenario& scenario = scenarios[index[i].scenario];
    const int frame = index[i].frame;
    ExpertInputAt(scenario, frame, f.history_frames, &input);
    Trajectory target = ExpertFuture(scenario, frame, f.future_poses);
    bool drop_dynamics = false;
    if (augment) {
      Rng rng(DeriveSeed(seed, scenario.id, frame));
      PerturbSample(options_.augmentation, rng, &input, &target);
      Rng dropout_rng(DeriveSeed(DeriveSeed(seed, "dynamics_dropout"), scenario.id, frame));
      drop_dynamics = f.ego_dynamics && DropsDynamics(options_.augmentation, dropout_rng);
    }
    items.push_back(features.Build(input).Clone());
    if (drop_dynamics) items.back().ego_current.slice(1, 4, 6).zero_();
    targets.push_back(NormalisedTarget(target, input.ego.pose));
  }
  return {SceneFeatures::Stack(items), torch::cat(targets, 0)};
}

DenoiserTrainer::Noise DenoiserTrainer::DrawNoise(int64_t batch, std::uint64_t seed) const {
  torch::manual_seed(seed);
  Noise noise;
  noise.t = torch::rand({batch}) * (1.0 - 1e-3) + 1e-3;
  noise.z = torch::randn({batch, options_.model.features().future_poses, 4});
  return noise;
}

torch::Tensor DenoiserTrainer::SquaredError(DenoiserNet& net, const Batch& batch,
                                            const Noise& noise, double smoothness_weight) {
  const int64_t b = batch.x0.size(0);
  const double b0 = options_.sampler.schedule.beta_min, b1 = options_.sampler.schedule.beta_max;
  const torch::Tensor& t = noise.t;
  const torch::Tensor log_alpha = -0.25 * t * t * (b1 - b0) - 0.5 * t * b0;
  const torch::Tensor alpha = log_alpha.exp().view({b, 1, 1});
  const torch::Tensor sigma = (1.0 - alpha * alpha).sqrt();
  const torch::Tensor future = batch.x0.slice(1, 1);
  const torch::Tensor noisy = alpha * future + sigma * noise.z;
  const torch::Tensor x_t = torch::cat({batch.x0.slice(1, 0, 1), noisy}, 1);
  const torch::Tensor pred = net->forward(x_t, t, batch.features);
  torch::Tensor error = (pred.slice(1, 1) - future).square().sum();
  if (smoothness_weight > 0.0) {
    const torch::Tensor x0_hat = torch::cat({batch.x0.slice(1, 0, 1), pred.slice(1, 1)}, 1);
    error = error + smoothness_weight * SecondDifferenceError(x0_hat, batch.x0);
  }
  return error;
}

torch::Tensor DenoiserTrainer::Loss(DenoiserNet& net, const Batch& batch, std::uint64_t seed) {
  return SquaredError(net, batch, DrawNoise(batch.x0.size(0), seed), 0.0) /
         batch.x0.slice(1, 1).numel();
}

void DenoiserTrainer::UpdateEma() {
  torch::NoGradGuard no_grad;
  auto src = net_->parameters();
  auto dst = ema_->parameters();
  // Warm-up of the decay (ema_warmup), d_k = min(d, (1 + k) / (10 + k)) at update k: with a fixed d
  // the average keeps a share d^k of the random initial weights (14 % after 2000 steps at 0.999).
  const double k = static_cast<double>(step_);
  const double d = options_.ema_warmup ? std::min(options_.ema_decay, (1.0 + k) / (10.0 + k))
                                       : options_.ema_decay;
  for (size_t i = 0; i < src.size(); ++i) dst[i].mul_(d).add_(src[i], 1.0 - d);
}

double DenoiserTrainer::ShardLoss(int k, int shards, const std::vector<int>& indices,
                                  std::uint64_t seed, const Noise& noise) {
  torch::set_num_threads(1);
  const int64_t b = static_cast<int64_t>(indices.size());
  const int64_t lo = b * k / shards, hi = b * (k + 1) / shards;
  const std::vector<int> part(indices.begin() + lo, indices.begin() + hi);
  DenoiserNet& net = k == 0 ? net_ : replicas_[k - 1].net;
  FeatureBuilder& features = k == 0 ? features_ : replicas_[k - 1].features;
  const Batch batch = MakeBatch(features, train_, train_index_, part, seed, true);
  const Noise slice{noise.t.slice(0, lo, hi), noise.z.slice(0, lo, hi)};
  const double elements = static_cast<double>(b) * options_.model.features().future_poses * 4;
  const torch::Tensor loss = SquaredError(net, batch, slice, options_.smoothness_weight) / elements;
  loss.backward();
  return loss.item<double>();
}

void DenoiserTrainer::AddReplicaGradients(int shards) {
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> params = net_->parameters();
  for (int k = 1; k < shards; ++k) {
    const std::vector<torch::Tensor> shard = replicas_[k - 1].net->parameters();
    for (size_t i = 0; i < params.size(); ++i) {
      if (!shard[i].grad().defined()) continue;
      if (params[i].grad().defined()) {
        params[i].mutable_grad().add_(shard[i].grad());
      } else {
        params[i].mutable_grad() = shard[i].grad().clone();
      }
    }
  }
}

double DenoiserTrainer::ShardedBackward(const std::vector<int>& indices, std::uint64_t seed) {
  const int64_t b = static_cast<int64_t>(indices.size());
  const int shards = static_cast<int>(std::min<int64_t>(1 + replicas_.size(), b));
  const Noise noise = DrawNoise(b, seed);
  for (int k = 1; k < shards; ++k) {
    CopyParameters(net_, replicas_[k - 1].net);
    replicas_[k - 1].net->train();
    replicas_[k - 1].net->zero_grad();
  }
  std::vector<double> losses(shards, 0.0);
  std::vector<std::exception_ptr> errors(shards);
  auto run_shard = [&](int k) {
    try {
      losses[k] = ShardLoss(k, shards, indices, seed, noise);
    } catch (...) {
      errors[k] = std::current_exception();
    }
  };
  std::vector<std::thread> workers;
  for (int k = 1; k < shards; ++k) workers.emplace_back(run_shard, k);
  run_shard(0);
  for (std::thread& w : workers) w.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  AddReplicaGradients(shards);
  double loss = 0.0;
  for (double l : losses) loss += l;
  return loss;
}

double DenoiserTrainer::Step(const std::vector<int>& indices, std::uint64_t step_seed) {
  for (int i : indices) {
    if (i < 0 || i >= num_train_samples()) {
      throw std::out_of_range("DenoiserTrainer::Step: sample " + std::to_string(i) + " of " +
                              std::to_string(num_train_samples()));
    }
  }
  net_->train();
  const double lr = LearningRateAt(options_, step_, steps_per_epoch());
  for (auto& group : optimizer_->param_groups()) {
    static_cast<torch::optim::AdamWOptions&>(group.options()).lr(lr);
  }
  optimizer_->zero_grad();
  const double loss = ShardedBackward(indices, step_seed);
  torch::nn::utils::clip_grad_norm_(net_->parameters(), options_.grad_clip);
  optimizer_->step();
  UpdateEma();
  ++step_;
  return loss;
}

EpochMetrics DenoiserTrainer::Validate(DenoiserNet& net) {
  EpochMetrics m;
  if (val_index_.empty()) return m;
  torch::NoGradGuard no_grad;
  net->eval();
  double loss_sum = 0.0;
  int batches = 0;
  const int n = static_cast<int>(val_index_.size());
  for (int start = 0; start < n; start += 64) {
    std::vector<int> indices;
    for (int i = start; i < std::min(n, start + 64); ++i) indices.push_back(i);
    const Batch batch = MakeBatch(features_, val_, val_index_, indices, options_.seed, false);
    loss_sum += Loss(net, batch, DeriveSeed(options_.seed, "val", start)).item<double>();
    ++batches;
  }
  m.val_loss = loss_sum / batches;
  NetworkDenoiser denoiser(net);
  double ade = 0.0, fde = 0.0;
  const int horizon = options_.model.features().future_poses;
  for (const std::vector<double>& row :
       PlanDisplacements(denoiser, options_.sampler, val_, val_index_, options_.seed)) {
    ade += AverageDisplacement(row, horizon);
    fde += FinalDisplacement(row, horizon);
  }
  m.val_ade = ade / n;
  m.val_fde = fde / n;
  return m;
}

}  // namespace g2dp
