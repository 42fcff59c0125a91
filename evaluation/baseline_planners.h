// Baseline planners: log replay (the expert, privileged), constant velocity, and IDM along the
// route centreline with lead detection and red lights.
#pragma once

#include <string>
#include <vector>

#include "core/planner.h"
#include "evaluation/idm_agents.h"

namespace g2dp {

struct BaselinePlannerOptions {
  double horizon = 8.0;  // s
  double dt = 0.1;       // s
  template <typename V>
  void Visit(V& v) {
    v("horizon", horizon, "planned duration (s)");
    v("dt", dt, "time between planned poses (s)");
  }
  bool IsValid(std::string* error) const;
};

// Returns the expert log from the current frame on (pose 0 = the expert at now), as nuPlan's
// log-future planner. Reads PlannerInput::scenario; throws when it has no expert log.
class LogReplayPlanner : public Planner {
 public:
  explicit LogReplayPlanner(const BaselinePlannerOptions& options = {}) : options_(options) {}
  std::string_view name() const override { return "log_replay"; }
  Trajectory Plan(const PlannerInput& input, PlannerReport* report) override;

 private:
  BaselinePlannerOptions options_;
};

// Drives straight on at the current speed: pose_k = advance(ego, v k dt).
class ConstantVelocityPlanner : public Planner {
 public:
  explicit ConstantVelocityPlanner(const BaselinePlannerOptions& options = {})
      : options_(options) {}
  std::string_view name() const override { return "constant_velocity"; }
  Trajectory Plan(const PlannerInput& input, PlannerReport* report) override;

 private:
  BaselinePlannerOptions options_;
};

struct IdmPlannerOptions {
  BaselinePlannerOptions trajectory;
  IdmOptions idm;
  double decel_max = 3.0;       // m/s^2, the planner brakes harder than the IDM agents
  double lookahead = 120.0;     // m of route centreline
  double lateral_margin = 0.3;  // m added to the half widths for lead detection
  template <typename V>
  void Visit(V& v) {
    v("trajectory", trajectory, "horizon and step");
    v("idm", idm, "IDM parameters (target speed used when the lane has no limit)");
    v("decel_max", decel_max, "maximum braking (m/s^2)");
    v("lookahead", lookahead, "route centreline length followed (m)");
    v("lateral_margin", lateral_margin, "extra lateral clearance for lead detection (m)");
  }
  bool IsValid(std::string* error) const;
};

// Follows the route centreline (route lanes from the ego's lane on, then least-curvature
// successors) at IDM speed, behind the nearest agent on the centreline ahead (propagated at
// constant speed along it) or stopped at the start of a red lane.
class IdmPlanner : public Planner {
 public:
  explicit IdmPlanner(const IdmPlannerOptions& options = {}) : options_(options) {}
  std::string_view name() const override { return "idm"; }
  void Reset(const Scenario& scenario) override;
  Trajectory Plan(const PlannerInput& input, PlannerReport* report) override;

 private:
  struct Lead {
    double s = 0.0;      // arc length of its rear on the path
    double speed = 0.0;  // along the path
  };
  void BuildPath(const PlannerInput& input);
  IdmPlannerOptions options_;
  std::vector<int> path_lanes_;
  Polyline path_;
  std::vector<std::pair<double, int>> lane_starts_;  // (arc length, lane id) along path_
};

}  // namespace g2dp
