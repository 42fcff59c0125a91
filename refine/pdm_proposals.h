// Proposals of the `pdm` refiner (reference_planners.md 4.1 / 4.2): paths (the route centreline,
// the sampled path, each with parallel lateral offsets) times IDM target-speed fractions.
//
// Longitudinal profile along a path, from the ego's projection s_0 and speed v_0, Euler at dt:
//   a_k = clip(IDM(v_k, f v_limit, gap_k, v_lead_k), -b, a_max),  v_{k+1} = max(0, v_k + dt a_k),
//   s_{k+1} = s_k + dt v_{k+1},  pose_k = path.PoseAt(s_k),
// where the leader at step k is the nearest predicted agent (constant velocity) or red-light stop
// line ahead whose centre lies within the path corridor |lateral| < (W_ego + W_agent) / 2 + 0.3,
// with gap_k = s_lead - s_k - front_length - L_agent / 2 and v_lead its speed along the path.
#pragma once

#include <string>
#include <vector>

#include "core/planner.h"
#include "evaluation/idm_agents.h"
#include "evaluation/metrics.h"

namespace g2dp {

// The route lanes' centrelines joined (global frame), cropped to [s_ego - behind, s_ego + ahead];
// empty without a map or route.
Polyline RouteCenterline(const PlannerInput& input, double behind, double ahead);

// A path shifted by `offset` metres to its left (negative: right), point by point along the
// averaged normal of the adjacent segments.
Polyline OffsetPath(const Polyline& path, double offset);

// The sample's positions as a path, extended straight along its final heading by `extension` m.
Polyline SamplePath(const Trajectory& sample, double extension);

// Agents predicted at constant velocity as tracked objects, one list per step 0..steps.
std::vector<std::vector<TrackedObject>> PredictObjects(const PlannerInput& input, int steps,
                                                       double dt, double range);

// A path and what lies along it, shared by the proposals on it.
struct ProposalPath {
  std::string name;  // e.g. "centerline+1.0"
  Polyline path;
  double lateral_offset = 0.0;  // m, left positive, from the path it was offset from
  // Per step, the leaders on the path: arc length of the centre, half length, speed along path.
  struct Leader {
    double s = 0.0;
    double half_length = 0.0;
    double speed = 0.0;
  };
  std::vector<std::vector<Leader>> leaders;  // [step][leader]
};

// Finds the leaders on `path` for every step from the predicted objects and red stop lines.
ProposalPath MakeProposalPath(std::string name, Polyline path,
                              const std::vector<std::vector<TrackedObject>>& objects,
                              const PlannerInput& input, const VehicleParameters& vehicle);

// The IDM profile along the path at target speed `target_speed` as a trajectory of steps + 1
// poses (global frame, start_time = ego time).
Trajectory IdmProposal(const ProposalPath& path, const PlannerInput& input,
                       const VehicleParameters& vehicle, const IdmOptions& idm, double target_speed,
                       int steps, double dt);

// Braking along the path at `decel` until stopped (PDM-Closed's emergency brake).
Trajectory BrakingProposal(const Polyline& path, const PlannerInput& input, double decel, int steps,
                           double dt);

}  // namespace g2dp
