// `g2dp scenarios import --format commonroad|interaction DIR --out DIR` (see cmd_scenarios.h).
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "experiments/cmd_scenarios.h"
#include "scenarios/commonroad_importer.h"
#include "scenarios/interaction_importer.h"
#include "scenarios/scenario_io.h"

namespace g2dp {

int ImportScenarioFiles(const std::string& format, const std::string& in,
                        const std::string& out_dir, std::ostream& out) {
  ImportReport report;
  std::vector<Scenario> scenes;
  if (format == "commonroad") {
    scenes = ImportCommonRoadDataset(in, CommonRoadImportOptions{}, &report);
  } else if (format == "interaction") {
    scenes = ImportInteractionDataset(in, InteractionImportOptions{}, &report);
  } else {
    throw std::invalid_argument("unknown import format '" + format +
                                "'; known: commonroad, interaction");
  }
  for (const std::string& error : report.file_errors) out << "skipped: " << error << "\n";
  for (const std::string& reason : report.filtered) out << "filtered: " << reason << "\n";
  std::vector<std::string> files;
  for (const Scenario& s : scenes) {
    files.push_back(s.id + ".json.gz");
    WriteScenario(s, (std::filesystem::path(out_dir) / files.back()).string());
  }
  const std::string suite = format + "_" + std::filesystem::path(in).filename().string();
  if (!files.empty()) WriteSuiteIndex(out_dir, suite, 0, files);
  out << report.Summary() << "; " << files.size() << " scenarios written to " << out_dir << "\n";
  return static_cast<int>(files.size());
}

void AddScenariosImportCommand(CLI::App* group) {
  CLI::App* cmd = group->add_subcommand(
      "import", "Convert recorded data (CommonRoad XML, INTERACTION CSV + Lanelet2) into a suite");
  auto format = std::make_shared<std::string>();
  auto in = std::make_shared<std::string>();
  auto out_dir = std::make_shared<std::string>();
  cmd->add_option("--format", *format, "input format")
      ->required()
      ->check(CLI::IsMember({"commonroad", "interaction"}));
  cmd->add_option("DIR", *in, "dataset folder (or one CommonRoad file)")->required();
  cmd->add_option("--out", *out_dir, "folder for the suite (<id>.json.gz + index.json)")
      ->required();
  cmd->callback([format, in, out_dir] {
    if (ImportScenarioFiles(*format, *in, *out_dir, std::cout) == 0) throw CLI::RuntimeError(1);
  });
}

}  // namespace g2dp
