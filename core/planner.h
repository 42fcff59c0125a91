// The planner interface: everything a planner may see at one simulation step, and the trajectory
// it returns (global frame, rear axle, pose 0 = the current ego pose).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/scenario.h"
#include "core/trajectory.h"

namespace g2dp {

// An agent as observed up to now: its box and its states over the history window (oldest first,
// last = current; invalid where unobserved).
struct ObservedAgent {
  int id = -1;
  AgentType type = AgentType::kVehicle;
  double length = 0.0;
  double width = 0.0;
  std::vector<AgentState> history;

  const AgentState& current() const { return history.back(); }
};

struct PlannerInput {
  int frame = 0;                      // scenario frame of the current step
  double time = 0.0;                  // s since the scenario start
  EgoState ego;                       // current ego state
  std::vector<EgoState> ego_history;  // oldest first, last = current
  std::vector<ObservedAgent> agents;  // agents valid at the current frame
  const Map* map = nullptr;
  const Route* route = nullptr;
  const VehicleParameters* vehicle = nullptr;
  // The scenario itself, for privileged planners and oracle baselines only (log replay, oracle
  // occupancy, sparse oracle guidance). Honest planners must not read it.
  const Scenario* scenario = nullptr;

  // Traffic-light state of a lane now.
  TrafficLightState LightState(int lane_id) const;
};

// Outcome details a planner can report with each call (timings go into the SimulationLog).
struct PlannerReport {
  std::string summary;
};

class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string_view name() const = 0;
  // Called once before a scenario's first step.
  virtual void Reset(const Scenario& /*scenario*/) {}
  // The plan for this step: at least 2 poses, dt > 0, global frame.
  virtual Trajectory Plan(const PlannerInput& input, PlannerReport* report = nullptr) = 0;
};

// Implemented by planners that sample several trajectories (the diffusion planner's S samples), so
// that a refiner can score them all.
class CandidateSource {
 public:
  virtual ~CandidateSource() = default;
  // The candidates of the last Plan(input) call, global frame; empty when there are none.
  virtual std::vector<Trajectory> LastCandidates(const PlannerInput& input) const = 0;
};

}  // namespace g2dp
