// Hand-built scenes for the evaluation tests: straight roads along +x, ego states and objects.
#pragma once

#include <vector>

#include "core/scenario.h"
#include "evaluation/metrics.h"

namespace g2dp::testing {

constexpr double kLaneWidth = 3.5;

// `num_lanes` parallel lanes along +x from x0 to x1, lane k centred at y = k * 3.5, ids 1 + k,
// one roadblock (id `roadblock`), speed limit `speed_limit`; the drivable area is exactly the
// lanes' union.
Map StraightRoad(int num_lanes = 2, double x0 = -100.0, double x1 = 300.0,
                 double speed_limit = 15.0, int roadblock = 0);
// A lane along +x from x0 to x1 at lateral y, with the given id / roadblock.
Lane StraightLane(int id, double x0, double x1, double y, int roadblock, double speed_limit);

// Ego state at the rear axle.
EgoState Ego(double time, double x, double y, double heading, double speed, double ax = 0.0);
// Rear-axle x such that the box centre is at `center_x` (heading 0).
double RearAxleForCenter(double center_x);

TrackedObject Object(int id, AgentType type, double x, double y, double heading, double speed,
                     double length = 4.5, double width = 2.0);

// A metric input with `n` samples of ego moving along +x at `speed` from rear-axle x0 on lane y,
// no objects.
MetricInput StraightDrive(const MapIndex* map, int n, double x0, double y, double speed);

// A scenario on StraightRoad(2): the expert drives lane 0 at `speed` from x = 0, with 20 history
// frames and `future_frames` frames from the start; a lead vehicle `lead_gap` m ahead (centre to
// centre) at `lead_speed` (no lead when lead_gap <= 0).
Scenario StraightScenario(double speed = 10.0, double lead_gap = 30.0, double lead_speed = 10.0,
                          int future_frames = 151);

}  // namespace g2dp::testing
