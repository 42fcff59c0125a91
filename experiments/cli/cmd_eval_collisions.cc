// `g2dp eval collisions LOG_DIR --suite SUITE [--at-fault]`: every first contact of the ego with a
// track in the logs of `g2dp simulate --save-logs`, classified as nuPlan's no-at-fault-collisions
// metric classifies it (evaluation/metrics.h 2.1: stopped ego, stopped track, active front / rear
// / lateral; at fault or not), one CSV line each, then the at-fault ones counted by collision type
// and track type. The scenarios come from the suite the logs were run on (matched by id), e.g.
//
//   g2dp simulate --suite data/suites/tafbw --planner unguided --mode nr --save-logs --out runs/u
//   g2dp eval collisions runs/u/logs --suite data/suites/tafbw --at-fault
#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <stdexcept>

#include "evaluation/map_index.h"
#include "evaluation/simulator.h"
#include "experiments/cli/commands.h"
#include "scenarios/scenario_io.h"

namespace g2dp {
namespace {

namespace fs = std::filesystem;

struct CollisionsArgs {
  std::string logs, suite;
  bool at_fault_only = false;
};

// Scenario id (the file name up to its first dot) -> file, over the suite's files.
std::map<std::string, std::string> SuiteFilesById(const std::string& suite) {
  std::map<std::string, std::string> by_id;
  for (const std::string& file : ListSuiteFiles(ResolveSuitePath(suite))) {
    const std::string name = fs::path(file).filename().string();
    by_id[name.substr(0, name.find('.'))] = file;
  }
  return by_id;
}

std::vector<std::string> LogFiles(const std::string& dir) {
  if (!fs::is_directory(dir)) throw std::invalid_argument("eval collisions: no folder " + dir);
  std::vector<std::string> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.size() > 8 && name.substr(name.size() - 8) == ".json.gz") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    throw std::invalid_argument("eval collisions: no *.json.gz logs in " + dir +
                                " (run g2dp simulate with --save-logs)");
  }
  return files;
}

double TrackSpeed(const std::vector<TrackedObject>& objects, int track_id) {
  for (const TrackedObject& o : objects) {
    if (o.id == track_id) return o.speed();
  }
  return 0.0;
}

void RunCollisions(const CollisionsArgs& args) {
  const std::map<std::string, std::string> scenarios = SuiteFilesById(args.suite);
  std::map<std::string, int> at_fault_counts;  // "collision type,track type"
  int logs = 0, logs_at_fault = 0;
  std::cout << "scenario,mode,step,time_s,track_id,track_type,collision_type,at_fault,"
               "ego_speed_mps,track_speed_mps,energy\n"
            << std::fixed << std::setprecision(2);
  for (const std::string& file : LogFiles(args.logs)) {
    const SimulationLog log = ReadSimulationLog(file);
    const auto found = scenarios.find(log.scenario_id);
    if (found == scenarios.end()) {
      throw std::invalid_argument("eval collisions: " + file + ": scenario '" + log.scenario_id +
                                  "' is not in suite " + args.suite);
    }
    const Scenario scenario = ReadScenario(found->second);
    const MapIndex map(scenario.map);
    CollisionResult result;
    EvaluateLog(scenario, map, log, {}, &result);
    const std::vector<EgoState> ego = log.EgoStates();
    const std::vector<std::vector<TrackedObject>> objects = log.Objects();
    ++logs;
    bool any_at_fault = false;
    for (const Collision& c : result.collisions) {
      if (args.at_fault_only && !c.at_fault) continue;
      any_at_fault = any_at_fault || c.at_fault;
      if (c.at_fault) {
        ++at_fault_counts[std::string(CollisionTypeToString(c.type)) + "," +
                          AgentTypeToString(c.track_type)];
      }
      std::cout << log.scenario_id << "," << SimulationModeToString(log.mode) << "," << c.step
                << "," << ego[c.step].time << "," << c.track_id << ","
                << AgentTypeToString(c.track_type) << "," << CollisionTypeToString(c.type) << ","
                << (c.at_fault ? 1 : 0) << "," << ego[c.step].vx << ","
                << TrackSpeed(objects[c.step], c.track_id) << "," << c.energy << "\n";
    }
    logs_at_fault += any_at_fault;
  }
  std::cerr << logs << " logs, " << logs_at_fault << " with an at-fault collision; at-fault "
            << "first contacts by collision type and track type:\n";
  for (const auto& [key, n] : at_fault_counts) std::cerr << "  " << key << ": " << n << "\n";
}

}  // namespace

void AddEvalCollisionsCommand(CLI::App& app) {
  CLI::App* group = GroupCommand(app, "eval", "Evaluate components and planners");
  auto args = std::make_shared<CollisionsArgs>();
  CLI::App* cmd = group->add_subcommand(
      "collisions", "Every collision in simulation logs, classified as nuPlan's metric does");
  cmd->add_option("logs", args->logs, "folder of simulation logs (g2dp simulate --save-logs)")
      ->required();
  cmd->add_option("--suite", args->suite, "the suite the logs were run on")->required();
  cmd->add_flag("--at-fault", args->at_fault_only, "only the at-fault collisions");
  cmd->callback([args] { RunCollisions(*args); });
}

}  // namespace g2dp
