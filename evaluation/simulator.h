// The closed-loop simulator (nuplan_metrics.md 1.1-1.5): from the scenario's start frame, at every
// 0.1 s step the planner sees a PlannerInput (ego and agents with a 2 s history), its trajectory
// is recorded and tracked by the two-stage controller for one step; agents are replayed from the
// log (non-reactive) or driven by IDM (reactive: start-frame vehicles; pedestrians and static
// objects replayed; cyclists absent). The history of N iterations has N - 1 samples: the last
// iteration is not propagated.
#pragma once

#include <string>

#include "core/planner.h"
#include "evaluation/controller.h"
#include "evaluation/idm_agents.h"
#include "evaluation/metrics.h"
#include "evaluation/simulation_log.h"

namespace g2dp {

struct SimulatorOptions {
  double duration = 15.0;    // s, capped by the scenario's length
  int history_samples = 21;  // ego / agent history given to the planner (2 s + current)
  // The ego state the run starts from (InitialEgoState): "nuplan" or "log".
  std::string initial_state = "nuplan";
  // m: the route shown to the planner runs on past its last lane by this much (ContinuedRoute);
  // 0 = the scenario's route. The metrics always use the scenario's own route and expert. The
  // procedural suites' routes end where the map does, so only recorded routes are continued.
  double route_continuation = 200.0;
  ControllerOptions controller;
  IdmOptions idm;
  MetricOptions metrics;

  template <typename V>
  void Visit(V& v) {
    v("duration", duration, "simulated time (s), capped by the scenario");
    v("history_samples", history_samples, "history samples in each PlannerInput");
    v("initial_state", initial_state,
      "nuplan (steering, steering rate, yaw rate, yaw acceleration 0) | log (log-derived)");
    v("route_continuation", route_continuation,
      "m the planner's route runs on past its last lane, straight on at forks (0: as recorded)");
    v("controller", controller, "two-stage controller (LQR + kinematic bicycle)");
    v("idm", idm, "reactive IDM agents");
    v("metrics", metrics, "metric thresholds");
  }
  bool IsValid(std::string* error) const;
};

struct SimulationResult {
  SimulationLog log;
  MetricScores scores;
  CollisionResult collisions;  // the contacts behind scores.no_at_fault_collisions
};

class Simulator {
 public:
  explicit Simulator(const SimulatorOptions& options = {});
  // Runs one scenario. Throws std::runtime_error naming the planner and step when the planner
  // returns an unusable trajectory (fewer than 2 poses, dt <= 0, non-finite poses).
  SimulationLog Run(const Scenario& scenario, Planner& planner, SimulationMode mode) const;
  // Run + metrics.
  SimulationResult RunAndEvaluate(const Scenario& scenario, Planner& planner,
                                  SimulationMode mode) const;
  const SimulatorOptions& options() const { return options_; }

 private:
  SimulatorOptions options_;
};

// The state a run starts from. "nuplan", as nuPlan's database loader builds it
// (EgoState.build_from_rear_axle with tire_steering_angle = 0 and the default angular_vel,
// angular_accel and tire_steering_rate = 0): scenario.ego_initial's pose, velocity and
// acceleration with steering angle, steering rate, yaw rate and yaw acceleration 0. "log":
// scenario.ego_initial as it is (the generator's finite differences of the log, so a start in a
// curve starts with its steering). Time is 0 in both. Throws std::invalid_argument on another name.
EgoState InitialEgoState(const Scenario& scenario, const std::string& initial_state);

// The expert's box centres at every iteration of the run (start frame on). Without an expert log
// (CommonRoad), the route itself stands in for the expert: RouteReferenceCenters.
std::vector<Vec2> ExpertCenters(const Scenario& scenario, int iterations);
// Points every `spacing` m along the route lanes' centrelines, from the projection of the ego's
// initial box centre on the first route lane to the projection of the goal's box centre on the
// last one; the expert progress along them is the route distance from the start to the goal.
// Empty when the route has no lanes; just the start point when the goal is not ahead of it.
std::vector<Vec2> RouteReferenceCenters(const Scenario& scenario, double spacing = 0.5);
// All metrics of a log against the scenario (its map and expert); `collisions`, when given,
// receives the first contacts of the ego with every track, classified as the
// no-at-fault-collisions metric classifies them (evaluation/metrics.h 2.1).
MetricScores EvaluateLog(const Scenario& scenario, const MapIndex& map, const SimulationLog& log,
                         const MetricOptions& options = {}, CollisionResult* collisions = nullptr);

}  // namespace g2dp
