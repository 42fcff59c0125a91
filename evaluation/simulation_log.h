// The record of one closed-loop run: per sample the ego state, the objects, the planner's
// trajectory and its wall time. Written as JSON (gzipped when the path ends in .gz).
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/trajectory.h"
#include "evaluation/metrics.h"

namespace g2dp {

enum class SimulationMode { kNonReactive, kReactive };
const char* SimulationModeToString(SimulationMode mode);  // "nr" / "r"
// Accepts "nr" / "non_reactive" and "r" / "reactive"; throws std::invalid_argument otherwise.
SimulationMode StringToSimulationMode(const std::string& name);

struct SimulationStep {
  int frame = 0;
  EgoState ego;
  std::vector<TrackedObject> objects;
  Trajectory plan;
  double planner_seconds = 0.0;
  std::string planner_summary;
};

struct SimulationLog {
  static constexpr int kFormatVersion = 1;
  std::string scenario_id;
  std::string scenario_type;
  std::string planner;
  SimulationMode mode = SimulationMode::kNonReactive;
  std::vector<SimulationStep> steps;

  std::vector<EgoState> EgoStates() const;
  std::vector<std::vector<TrackedObject>> Objects() const;
  double MeanPlannerSeconds() const;
};

class SimulationLogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

nlohmann::json SimulationLogToJson(const SimulationLog& log);
// Throws SimulationLogError naming `source` and the field on malformed input.
SimulationLog SimulationLogFromJson(const nlohmann::json& json, const std::string& source);
void WriteSimulationLog(const SimulationLog& log, const std::string& path);
SimulationLog ReadSimulationLog(const std::string& path);

}  // namespace g2dp
