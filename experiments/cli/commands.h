// The g2dp command line: every subcommand group adds itself to the CLI11 app through one
// function, listed in BuiltinCommands() (commands.cc). A new subcommand is a new file plus one
// line there.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace g2dp {

using CommandAdder = void (*)(CLI::App& app);

// The subcommand group `name` (e.g. "scenarios", "train", "eval"), created on first use, so that
// several files can add subcommands to one group without knowing about each other.
CLI::App* GroupCommand(CLI::App& app, const std::string& name, const std::string& description);

void AddVersionCommand(CLI::App& app);
// scenarios show / validate / render (cmd_scenarios.cc).
void AddScenariosCommands(CLI::App& app);
void AddScenarioGenerateCommands(CLI::App& app);
// simulate (cmd_simulate.cc) and render log (cmd_render_log.cc).
void AddSimulateCommand(CLI::App& app);
void AddRenderLogCommand(CLI::App& app);
// `train occupancy`, `eval occupancy`, `render cost-volume` (occupancy layer).
void AddTrainOccupancyCommand(CLI::App& app);
void AddEvalOccupancyCommand(CLI::App& app);
// `eval compare`: ablation tables with deltas (cmd_eval_compare.cc).
void AddEvalCompareCommand(CLI::App& app);
// `eval collisions`: the collisions of simulation logs, classified (cmd_eval_collisions.cc).
void AddEvalCollisionsCommand(CLI::App& app);
// `render cost-volume` (cmd_render.cc).
void AddRenderCostVolumeCommand(CLI::App& app);

// `train denoiser` (cmd_train_denoiser.cc), `eval denoiser` (cmd_eval_denoiser.cc).
void AddTrainDenoiserCommand(CLI::App& app);
void AddEvalDenoiserCommand(CLI::App& app);
// `render guidance` (cmd_render.cc).
void AddRenderGuidanceCommand(CLI::App& app);

// `experiment run | merge | report | slurm` (cmd_experiment.cc).
void AddExperimentCommands(CLI::App& app);
// `reproduce [--quick]` (cmd_reproduce.cc).
void AddReproduceCommand(CLI::App& app);

// Every built-in subcommand group, in --help order.
std::vector<CommandAdder> BuiltinCommands();

}  // namespace g2dp
