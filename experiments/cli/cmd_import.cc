// `g2dp scenarios import --format commonroad|interaction DIR --out DIR` and
// `g2dp scenarios import --preset ngsim|tafbw [--data-root DIR] [--out DIR]` (see
// cmd_scenarios.h). A preset names the zero-shot suite built from the recorded data in
// ../shared/data, read in place:
//   ngsim: CommonRoad, <data-root>/commonroad-ngsim/scenarios -> data/suites/ngsim
//   tafbw: INTERACTION format, <data-root>/taf-bw -> data/suites/tafbw
// The data root defaults to $G2DP_SHARED_DATA_DIR, else ../shared/data (relative to the
// working directory, the repository root).
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "experiments/cli/cmd_scenarios.h"
#include "scenarios/commonroad_importer.h"
#include "scenarios/interaction_importer.h"
#include "scenarios/scenario_io.h"

namespace g2dp {
namespace {

namespace fs = std::filesystem;

struct ImportPreset {
  const char* name;
  const char* format;
  const char* input;        // relative to the data root
  double min_ego_future_s;  // interaction: shortest ego track after the start, s
};

// TAF-BW tracks are short (of 282 cars, 29 cover the 2 s history + 8 s, 76 cover 2 s + 5 s), so
// its preset accepts egos with 5 s of future; the scene then lasts as long as the ego's track.
constexpr ImportPreset kPresets[] = {
    {"ngsim", "commonroad", "commonroad-ngsim/scenarios", 8.0},
    {"tafbw", "interaction", "taf-bw", 5.0},
};

std::string DefaultDataRoot() {
  const char* env = std::getenv("G2DP_SHARED_DATA_DIR");
  return env != nullptr && *env != '\0' ? env : "../shared/data";
}

int ImportWithSuiteName(const std::string& format, const std::string& in,
                        const std::string& out_dir, const std::string& suite,
                        const InteractionImportOptions& interaction, const ImportFlags& flags,
                        std::ostream& out) {
  ImportReport report;
  std::vector<Scenario> scenes;
  if (format == "commonroad") {
    CommonRoadImportOptions commonroad;
    commonroad.unknown_speed_limit_kmh = flags.unknown_speed_limit_kmh;
    scenes = ImportCommonRoadDataset(in, commonroad, &report);
  } else if (format == "interaction") {
    scenes = ImportInteractionDataset(in, interaction, &report);
  } else {
    throw std::invalid_argument("unknown import format '" + format +
                                "'; known: commonroad, interaction");
  }
  for (const std::string& error : report.file_errors) out << "skipped: " << error << "\n";
  for (const std::string& reason : report.filtered) out << "filtered: " << reason << "\n";
  for (const std::string& warning : report.warnings) out << "warning: " << warning << "\n";
  std::vector<std::string> files;
  fs::create_directories(out_dir);
  for (const Scenario& s : scenes) {
    files.push_back(s.id + ".json.gz");
    WriteScenario(s, (fs::path(out_dir) / files.back()).string());
  }
  if (!files.empty()) WriteSuiteIndex(out_dir, suite, 0, files);
  out << report.Summary() << "; " << files.size() << " scenarios written to " << out_dir
      << " (suite '" << suite << "')\n";
  return static_cast<int>(files.size());
}

}  // namespace

int ImportScenarioFiles(const std::string& format, const std::string& in,
                        const std::string& out_dir, std::ostream& out, const ImportFlags& flags) {
  InteractionImportOptions interaction;
  interaction.agent_smooth_frames = flags.agent_smooth_frames;
  return ImportWithSuiteName(format, in, out_dir, format + "_" + fs::path(in).filename().string(),
                             interaction, flags, out);
}

int ImportPresetSuite(const std::string& preset, const std::string& data_root,
                      const std::string& out_dir, std::ostream& out, const ImportFlags& flags) {
  for (const ImportPreset& p : kPresets) {
    if (preset != p.name) continue;
    const std::string root = data_root.empty() ? DefaultDataRoot() : data_root;
    const std::string in = (fs::path(root) / p.input).string();
    if (!fs::exists(in)) {
      throw std::invalid_argument("preset '" + preset + "': " + in +
                                  " does not exist (set --data-root or G2DP_SHARED_DATA_DIR)");
    }
    const std::string out_path = out_dir.empty() ? "data/suites/" + preset : out_dir;
    out << "importing " << p.format << " data from " << in << "\n";
    InteractionImportOptions interaction;
    interaction.min_ego_future_s = p.min_ego_future_s;
    interaction.agent_smooth_frames = flags.agent_smooth_frames;
    return ImportWithSuiteName(p.format, in, out_path, preset, interaction, flags, out);
  }
  throw std::invalid_argument("unknown import preset '" + preset + "'; known: ngsim, tafbw");
}

void AddScenariosImportCommand(CLI::App* group) {
  CLI::App* cmd = group->add_subcommand(
      "import",
      "Convert recorded data (CommonRoad XML, INTERACTION CSV + Lanelet2) into a suite; "
      "--preset ngsim|tafbw builds the zero-shot suites data/suites/{ngsim,tafbw}");
  auto format = std::make_shared<std::string>();
  auto preset = std::make_shared<std::string>();
  auto data_root = std::make_shared<std::string>();
  auto in = std::make_shared<std::string>();
  auto out_dir = std::make_shared<std::string>();
  auto flags = std::make_shared<ImportFlags>();
  CLI::Option* format_opt = cmd->add_option("--format", *format, "input format")
                                ->check(CLI::IsMember({"commonroad", "interaction"}));
  CLI::Option* preset_opt = cmd->add_option("--preset", *preset,
                                            "ngsim: CommonRoad NGSIM -> data/suites/ngsim; "
                                            "tafbw: TAF-BW intersections -> data/suites/tafbw")
                                ->check(CLI::IsMember({"ngsim", "tafbw"}));
  CLI::Option* in_opt = cmd->add_option("DIR", *in, "dataset folder (or one CommonRoad file)");
  cmd->add_option("--data-root", *data_root,
                  "with --preset: the shared data folder (default $G2DP_SHARED_DATA_DIR or "
                  "../shared/data)");
  cmd->add_option("--out", *out_dir,
                  "folder for the suite (<id>.json.gz + index.json); default with --preset: "
                  "data/suites/<preset>");
  cmd->add_option("--agent-smooth-frames", flags->agent_smooth_frames,
                  "interaction: smooth replayed agents' positions over this many frames (odd, "
                  ">= 5; 0: as recorded)");
  cmd->add_option("--unknown-speed-limit-kmh", flags->unknown_speed_limit_kmh,
                  "commonroad: km/h for lanelets the file gives no speed limit (0: unknown, as "
                  "in the file; NGSIM US-101's posted limit is 65 mph = 104.6 km/h)");
  preset_opt->excludes(format_opt)->excludes(in_opt);
  cmd->callback([format, preset, data_root, in, out_dir, flags] {
    int written = 0;
    if (!preset->empty()) {
      written = ImportPresetSuite(*preset, *data_root, *out_dir, std::cout, *flags);
    } else {
      if (format->empty() || in->empty() || out_dir->empty()) {
        throw CLI::ValidationError("import", "give --preset, or --format, DIR and --out");
      }
      written = ImportScenarioFiles(*format, *in, *out_dir, std::cout, *flags);
    }
    if (written == 0) throw CLI::RuntimeError(1);
  });
}

}  // namespace g2dp
