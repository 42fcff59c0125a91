#include "experiments/commands.h"

#include <iostream>

#include "core/provenance.h"

namespace g2dp {

void AddVersionCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("version", "Print the build's git revision and machine");
  cmd->callback([] {
    std::cout << ProvenanceJson(CurrentProvenance(), "").dump(2) << "\n";
  });
}

std::vector<CommandAdder> BuiltinCommands() {
  return {
      AddVersionCommand,
  };
}

}  // namespace g2dp
