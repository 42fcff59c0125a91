// `g2dp train occupancy --config FILE [key=value ...]`: trains the occupancy U-Net
// (occupancy/occupancy_training.h) on a scenario suite, resuming from the output folder's last
// checkpoint when there is one.
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/config.h"
#include "experiments/cli/commands.h"
#include "occupancy/occupancy_training.h"
#include "scenarios/scenario_io.h"

namespace g2dp {
namespace {

void RunTrainOccupancy(const std::string& config_path, const std::vector<std::string>& overrides) {
  ConfigNode node = ConfigNode::FromFile(config_path);
  node.ApplyOverrides(overrides);
  auto config = ReadOptions<OccupancyTrainConfig>(node);
  // Bare suite names ("train", "val") name folders under data/suites, as in `g2dp simulate`.
  config.train.train_suite = ResolveSuitePath(config.train.train_suite);
  std::cout << "loading " << config.train.train_suite << "\n" << std::flush;
  const std::vector<Scenario> train =
      LoadSuite(config.train.train_suite, config.train.max_scenarios);
  std::vector<Scenario> val;
  bool have_val = true;
  try {
    config.train.val_suite = ResolveSuitePath(config.train.val_suite);
  } catch (const std::invalid_argument&) {
    have_val = false;
  }
  if (have_val) {
    val = LoadSuite(config.train.val_suite, config.train.max_scenarios);
  } else {
    std::cout << "validation suite '" << config.train.val_suite
              << "' not found: validating on nothing\n";
  }
  std::cout << train.size() << " training and " << val.size() << " validation scenarios\n";
  const OccupancyTrainResult r = TrainOccupancyUNet(config, train, val, std::cout);
  std::cout << "done: " << r.epochs_done << " epochs, " << r.steps << " steps, train loss "
            << r.last_train_loss << ", validation loss " << r.last_val_loss << "; checkpoint in "
            << config.train.output << "\n";
}

}  // namespace

void AddTrainOccupancyCommand(CLI::App& app) {
  CLI::App* group = GroupCommand(app, "train", "Train the learned components");
  CLI::App* cmd = group->add_subcommand("occupancy", "Train the occupancy U-Net with focal loss");
  auto config = std::make_shared<std::string>();
  auto overrides = std::make_shared<std::vector<std::string>>();
  cmd->add_option("--config", *config, "training config (YAML, OccupancyTrainConfig)")->required();
  cmd->add_option("overrides", *overrides, "dotted overrides, e.g. train.epochs=2");
  cmd->callback([config, overrides] { RunTrainOccupancy(*config, *overrides); });
}

}  // namespace g2dp
