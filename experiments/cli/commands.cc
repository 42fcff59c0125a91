#include "experiments/cli/commands.h"

#include <iostream>

#include "core/provenance.h"

namespace g2dp {

CLI::App* GroupCommand(CLI::App& app, const std::string& name, const std::string& description) {
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    if (sub->get_name() == name) return sub;
  }
  CLI::App* group = app.add_subcommand(name, description);
  group->require_subcommand(1);
  return group;
}

void AddVersionCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("version", "Print the build's git revision and machine");
  cmd->callback([] { std::cout << ProvenanceJson(CurrentProvenance(), "").dump(2) << "\n"; });
}

std::vector<CommandAdder> BuiltinCommands() {
  // clang-format off
  return {
      AddVersionCommand,
      AddScenariosCommands,
      AddScenarioGenerateCommands,
      AddTrainOccupancyCommand,
      AddTrainDenoiserCommand,
      AddEvalOccupancyCommand,
      AddEvalDenoiserCommand,
      AddEvalCompareCommand,
      AddEvalCollisionsCommand,
      AddRenderCostVolumeCommand,
      AddRenderGuidanceCommand,
      AddSimulateCommand,
      AddExperimentCommands,
      AddReproduceCommand,
      AddRenderLogCommand,
  };
  // clang-format on
}

}  // namespace g2dp
