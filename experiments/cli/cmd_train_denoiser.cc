// `g2dp train denoiser --config FILE [key=value ...]`: trains the diffusion denoiser on a suite's
// expert logs (diffusion/denoiser_trainer.h) and writes the checkpoint with its resolved config.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "core/config.h"
#include "diffusion/denoiser_trainer.h"
#include "experiments/cli/commands.h"

namespace g2dp {
namespace {

struct TrainDenoiserArgs {
  std::string config;
  std::vector<std::string> overrides;
};

void RunTrainDenoiser(const TrainDenoiserArgs& args) {
  ConfigNode node = args.config.empty() ? ConfigNode() : ConfigNode::FromFile(args.config);
  node.ApplyOverrides(args.overrides);
  const DenoiserTrainerOptions options = ReadOptions<DenoiserTrainerOptions>(node);
  const std::string resolved = YAML::Dump(WriteOptions(options));
  std::vector<Scenario> train = DenoiserTrainer::LoadSuite(options.train_suite);
  std::vector<Scenario> val;
  if (!options.val_suite.empty()) val = DenoiserTrainer::LoadSuite(options.val_suite);
  DenoiserTrainer trainer(options, std::move(train), std::move(val));
  std::filesystem::create_directories(options.output_dir);
  std::ofstream(options.output_dir + "/config.yaml") << resolved << "\n";
  const std::vector<EpochMetrics> metrics = trainer.Run(resolved);
  if (!metrics.empty()) {
    const EpochMetrics& m = metrics.back();
    std::cout << "denoiser: epoch " << m.epoch << ", val ADE " << m.val_ade << " m, FDE "
              << m.val_fde << " m, " << m.samples_per_second << " samples/s, wall " << m.wall_s
              << " s -> " << options.output_dir << "\n";
  }
}

}  // namespace

void AddTrainDenoiserCommand(CLI::App& app) {
  CLI::App* group = GroupCommand(app, "train", "Train the learned models");
  CLI::App* cmd = group->add_subcommand(
      "denoiser", "Train the diffusion denoiser on a suite's expert logs (resumable)");
  auto args = std::make_shared<TrainDenoiserArgs>();
  cmd->add_option("--config", args->config, "trainer YAML (experiments/configs/denoiser*.yaml)");
  cmd->add_option("overrides", args->overrides, "dotted overrides, e.g. epochs=4 model.hidden=96");
  cmd->callback([args] { RunTrainDenoiser(*args); });
}

}  // namespace g2dp
