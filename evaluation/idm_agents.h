// Reactive agents for CLS-R (nuplan_metrics.md 1.5): every vehicle present at the start frame
// becomes an IDM agent on its lane (snapped to the centreline), extends its route through
// outgoing lanes (green or unsignalled, least curvature first), stops for red lights and for the
// nearest object on its path-to-go, and is removed for good beyond 100 m from the ego. IDM:
//   s* = s0 + v T + v (v - v_lead) / (2 sqrt(a b)),  s = max(gap - length_rear, s0),
//   dv/dt = a (1 - (v / v_target)^4 - (s* / s)^2),
//   progress += h v,  v = max(0, v + h clip(dv/dt, -b, a)).
#pragma once

#include <string>
#include <vector>

#include "core/scenario.h"
#include "evaluation/metrics.h"
#include "evaluation/shapes.h"

namespace g2dp {

struct IdmOptions {
  double target_velocity = 10.0;  // m/s, when the lane has no speed limit
  double min_gap = 1.0;           // s0, m
  double headway_time = 1.5;      // T, s
  double accel_max = 1.0;         // a, m/s^2
  double decel_max = 2.0;         // b, m/s^2
  double exponent = 4.0;
  double minimum_path_length = 20.0;  // m
  double radius = 100.0;              // m, agents farther from the ego are removed

  template <typename V>
  void Visit(V& v) {
    v("target_velocity", target_velocity, "desired speed without a lane speed limit (m/s)");
    v("min_gap", min_gap, "minimum gap to the lead s0 (m)");
    v("headway_time", headway_time, "time headway T (s)");
    v("accel_max", accel_max, "maximum acceleration a (m/s^2)");
    v("decel_max", decel_max, "maximum deceleration b (m/s^2)");
    v("exponent", exponent, "acceleration exponent");
    v("minimum_path_length", minimum_path_length, "route is extended below this + v T (m)");
    v("radius", radius, "agents beyond this distance from the ego are removed (m)");
  }
  bool IsValid(std::string* error) const;
};

// The IDM acceleration dv/dt (unclipped) for speed v, desired speed v_target, gap s (already
// net of length_rear) and lead speed v_lead.
double IdmAcceleration(const IdmOptions& options, double v, double v_target, double gap,
                       double v_lead);

class IdmAgents {
 public:
  // Builds the agents from the vehicles valid at the scenario's start frame.
  IdmAgents(const Scenario& scenario, const MapIndex& map, const IdmOptions& options,
            const EgoState& ego);

  // Advances every agent by `tspan` reacting to the ego at its current state and to the traffic
  // lights and open-loop objects of `next_frame`.
  void Propagate(const EgoState& ego, int next_frame, double tspan);

  // Current agents as tracked objects, appended to `out`.
  void AppendObjects(std::vector<TrackedObject>* out) const;
  int size() const { return static_cast<int>(agents_.size()); }

 private:
  struct Agent {
    int id = -1;
    double length = 0.0, width = 0.0;
    std::vector<int> route;  // lane indices
    Polyline path;
    double progress = 0.0;
    double velocity = 0.0;
    double target_velocity = 10.0;
    Shape occupancy;  // box at build, projected footprint afterwards
  };

  OrientedBox BoxOf(const Agent& agent) const;
  void PlanRoute(Agent* agent, int frame) const;
  void ProjectedFootprint(const Agent& agent, Shape* out) const;
  void StopLines(const Agent& agent, int frame, std::vector<Shape>* out) const;

  const Scenario* scenario_;
  const MapIndex* map_;
  IdmOptions options_;
  std::vector<Agent> agents_;
};

// Open-loop objects of reactive mode at a frame: pedestrians and static objects from the log.
void AppendOpenLoopObjects(const Scenario& scenario, int frame, std::vector<TrackedObject>* out);
// Every agent valid at a frame, from the log (non-reactive mode).
void AppendLogObjects(const Scenario& scenario, int frame, std::vector<TrackedObject>* out);

}  // namespace g2dp
