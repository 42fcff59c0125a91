// Hand-built scenes for the occupancy tests: a straight two-lane road along global +x.
#pragma once

#include "core/planner.h"
#include "core/scenario.h"

namespace g2dp::occupancy_test {

constexpr double kLaneWidth = 3.5;

// Lanes 1 (centreline y = 0) and 2 (y = 3.5), both along +x from x = -120 to x = 220, sampled
// every 5 m, with boundaries, a drivable-area polygon, a crosswalk over x in [30, 34] and a
// traffic light on lane 1 with its stop line at x = 28 (red from frame `red_from`).
Map StraightRoad(int num_frames, int red_from);

// A scenario on StraightRoad: 20 history frames + 1 + `future_frames`, ego (expert log) driving
// along lane 1 from x = 0 at `ego_speed`, route = lane 1. No agents.
Scenario StraightRoadScenario(int future_frames = 60, double ego_speed = 5.0);

// An agent moving with constant velocity (vx, vy) and heading `heading`, from (x0, y0) at the
// scenario start frame; valid at every frame.
Agent ConstantVelocityAgent(const Scenario& scenario, int id, AgentType type, double x0, double y0,
                            double vx, double vy, double heading, double length = 4.5,
                            double width = 2.0);

// An observed agent with `history` states ending at position (x, y) now, moving at (vx, vy) with
// heading advancing at yaw rate `yaw_rate` (heading `heading` now), states 0.1 s apart.
ObservedAgent Observed(int id, AgentType type, double x, double y, double heading, double vx,
                       double vy, double length = 4.5, double width = 2.0, int history = 21,
                       double yaw_rate = 0.0);

// A PlannerInput with the given ego pose (no map, no route).
PlannerInput EgoOnlyInput(const Pose2& ego);

}  // namespace g2dp::occupancy_test
