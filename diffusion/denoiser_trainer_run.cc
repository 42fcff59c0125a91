// DenoiserTrainer::Run: the epoch loop with progress, CSV logs, checkpoints and resumption.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/provenance.h"
#include "core/rng.h"
#include "diffusion/denoiser_trainer.h"
#include "diffusion/network_denoiser.h"

namespace g2dp {
namespace {

using Clock = std::chrono::steady_clock;

std::string Hms(double s) {
  const int total = static_cast<int>(s);
  std::ostringstream out;
  out << total / 3600 << "h" << std::setw(2) << std::setfill('0') << (total / 60) % 60 << "m"
      << std::setw(2) << total % 60 << "s";
  return out.str();
}

// Fisher-Yates with the project's generator (std::shuffle's draws differ between libraries).
std::vector<int> Permutation(int n, std::uint64_t seed) {
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  Rng rng(seed);
  for (int i = n - 1; i > 0; --i) std::swap(order[i], order[rng() % (i + 1)]);
  return order;
}

nlohmann::json MetricsJson(const EpochMetrics& m) {
  return {{"epoch", m.epoch},       {"train_loss", m.train_loss},
          {"val_loss", m.val_loss}, {"val_ade_m", m.val_ade},
          {"val_fde_m", m.val_fde}, {"samples_per_second", m.samples_per_second},
          {"wall_s", m.wall_s}};
}

}  // namespace

std::vector<EpochMetrics> DenoiserTrainer::Run(const std::string& resolved_config_yaml) {
  namespace fs = std::filesystem;
  const std::string dir = options_.output_dir;
  fs::create_directories(dir);
  const std::string state_file = dir + "/trainer_state.json";
  int start_epoch = 0;
  double previous_wall = 0.0;
  nlohmann::json history = nlohmann::json::array();
  if (fs::exists(state_file)) {
    std::ifstream in(state_file);
    const nlohmann::json state = nlohmann::json::parse(in);
    start_epoch = state.at("epochs_done").get<int>();
    step_ = state.at("step").get<int64_t>();
    previous_wall = state.at("wall_s").get<double>();
    history = state.at("history");
    torch::load(net_, dir + "/train_net.pt");
    torch::load(ema_, dir + "/model.pt");
    torch::load(*optimizer_, dir + "/optimizer.pt");
    std::cerr << "train denoiser: resuming " << dir << " after epoch " << start_epoch << "\n";
  } else {
    std::ofstream(dir + "/loss.csv") << "step,epoch,loss,learning_rate,wall_s\n";
    std::ofstream(dir + "/val.csv") << "epoch,train_loss,val_loss,val_ade_m,val_fde_m,wall_s\n";
  }
  std::ofstream loss_csv(dir + "/loss.csv", std::ios::app);
  std::ofstream val_csv(dir + "/val.csv", std::ios::app);
  const int n = num_train_samples();
  const int steps_per_epoch = this->steps_per_epoch();
  const int total_steps = steps_per_epoch * (options_.epochs - start_epoch);
  const Clock::time_point start = Clock::now();
  std::vector<EpochMetrics> metrics;
  int steps_done = 0;
  std::cerr << "train denoiser: " << n << " samples, " << val_index_.size() << " val samples, "
            << net_->NumParameters() << " parameters, " << steps_per_epoch << " steps/epoch\n";
  for (int epoch = start_epoch; epoch < options_.epochs; ++epoch) {
    const std::vector<int> order = Permutation(n, DeriveSeed(options_.seed, "epoch", epoch));
    const Clock::time_point epoch_start = Clock::now();
    double loss_sum = 0.0;
    for (int b = 0; b < steps_per_epoch; ++b) {
      const int lo = b * options_.batch_size, hi = std::min(n, lo + options_.batch_size);
      const std::vector<int> indices(order.begin() + lo, order.begin() + hi);
      const double loss = Step(indices, DeriveSeed(options_.seed, "step", step_));
      loss_sum += loss;
      ++steps_done;
      const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
      const double lr = optimizer_->param_groups()[0].options().get_lr();
      loss_csv << step_ << "," << epoch << "," << loss << "," << lr << ","
               << previous_wall + elapsed << "\n";
      if (steps_done % options_.log_every == 0 || b + 1 == steps_per_epoch) {
        const double eta = elapsed / steps_done * (total_steps - steps_done);
        std::cerr << "epoch " << epoch + 1 << "/" << options_.epochs << " step " << b + 1 << "/"
                  << steps_per_epoch << " loss " << loss_sum / (b + 1) << " "
                  << std::setprecision(4) << steps_done * options_.batch_size / elapsed
                  << " samples/s, elapsed " << Hms(elapsed) << ", ETA " << Hms(eta) << "\n";
      }
    }
    loss_csv.flush();
    EpochMetrics m = Validate(ema_);
    m.epoch = epoch + 1;
    m.train_loss = loss_sum / steps_per_epoch;
    m.samples_per_second = n / std::chrono::duration<double>(Clock::now() - epoch_start).count();
    m.wall_s = previous_wall + std::chrono::duration<double>(Clock::now() - start).count();
    val_csv << m.epoch << "," << m.train_loss << "," << m.val_loss << "," << m.val_ade << ","
            << m.val_fde << "," << m.wall_s << "\n";
    val_csv.flush();
    std::cerr << "epoch " << m.epoch << ": train loss " << m.train_loss << ", val loss "
              << m.val_loss << ", val ADE " << m.val_ade << " m, FDE " << m.val_fde << " m\n";
    SaveDenoiserCheckpoint(ema_, dir);
    torch::save(net_, dir + "/train_net.pt");
    torch::save(*optimizer_, dir + "/optimizer.pt");
    history.push_back(MetricsJson(m));
    const nlohmann::json state = {
        {"epochs_done", m.epoch}, {"step", step_}, {"wall_s", m.wall_s}, {"history", history}};
    std::ofstream(state_file) << state.dump(2) << "\n";
    nlohmann::json summary =
        ProvenanceJson(CurrentProvenance("g2dp train denoiser"), resolved_config_yaml);
    summary["seed"] = options_.seed;
    summary["threads"] = options_.threads;
    summary["parameters"] = net_->NumParameters();
    summary["train_samples"] = n;
    summary["val_samples"] = val_index_.size();
    summary["wall_s"] = m.wall_s;
    summary["epochs"] = history;
    std::ofstream(dir + "/metrics.json") << summary.dump(2) << "\n";
    metrics.push_back(m);
    if (options_.time_budget_s > 0.0 && m.wall_s > options_.time_budget_s) {
      std::cerr << "train denoiser: time budget reached after epoch " << m.epoch << "\n";
      break;
    }
  }
  return metrics;
}

}  // namespace g2dp
