// `g2dp scenarios show | validate | render`: the functions behind the subcommands, callable from
// tests (AddScenariosCommands, in commands.h, wires them to the command line). Each writes its
// report to `out`; bad files are reported and the rest still processed.
#pragma once

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>

namespace g2dp {

// Prints a summary of one scenario file: id, type, tags, frames and duration, map counts, agents
// by type, ego start, expert-log speeds, route. Throws ScenarioFormatError on a bad file.
void ShowScenarioFile(const std::string& path, std::ostream& out);

// Reads and validates every file of a suite (a folder, an index or one scenario file): format
// errors and ValidateScenario problems are printed per file. Returns the number of files with
// problems (0 = all good).
int ValidateScenarioFiles(const std::string& path, std::ostream& out);

// Renders every scenario of a suite (or one file) at `frame` (-1 = start) as
// `<out_dir>/<scenario id>.png`. Returns the number of files that could not be rendered.
int RenderScenarioFiles(const std::string& path, const std::string& out_dir, int frame,
                        std::ostream& out);

// The options of `scenarios import` beyond its input and output.
struct ImportFlags {
  int agent_smooth_frames = 0;           // interaction: InteractionImportOptions'
  double unknown_speed_limit_kmh = 0.0;  // commonroad: CommonRoadImportOptions'
};

// Imports recorded data (`format` "commonroad" or "interaction") from `in` into `out_dir`: one
// `<id>.json.gz` per scene plus index.json. Bad files are reported and skipped, filtered scenes
// counted. Returns the number of scenes written. Throws std::invalid_argument on an unknown
// format (cmd_import.cc).
int ImportScenarioFiles(const std::string& format, const std::string& in,
                        const std::string& out_dir, std::ostream& out,
                        const ImportFlags& flags = {});

// The zero-shot suites from the recorded data (`preset` "ngsim": CommonRoad NGSIM under
// <data_root>/commonroad-ngsim/scenarios; "tafbw": <data_root>/taf-bw), written to `out_dir`
// (default data/suites/<preset>) with suite name = preset. An empty data_root means
// $G2DP_SHARED_DATA_DIR, else ../shared/data. Returns the number of scenes written; throws
// std::invalid_argument on an unknown preset or a missing data folder (cmd_import.cc).
int ImportPresetSuite(const std::string& preset, const std::string& data_root,
                      const std::string& out_dir, std::ostream& out, const ImportFlags& flags = {});

// Adds `import` to the `scenarios` group (called by AddScenariosCommands; cmd_import.cc).
void AddScenariosImportCommand(CLI::App* group);

}  // namespace g2dp
