// Hand-built scenes for the evaluation tests: straight roads along +x, ego states and objects.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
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

// A fork through an intersection (x in [0, 20], y in [-4, 12], intersection id 1), lanes 3.5 m
// wide, ids = lane ids:
//   lane 1 (roadblock 10, 10 m/s): y = 0, x in [-100, 0]; successors connectors 11 and 12;
//   connector 11 (roadblock 20, 5 m/s): (0, 0) -> (20, 0), successor lane 2;
//   connector 12 (roadblock 21, 5 m/s): (0, 0) -> (20, 8), successor lane 3;
//   lane 2 (roadblock 30, 20 m/s): y = 0, x in [20, 200];
//   lane 3 (roadblock 31, `lane3_speed_limit`): y = 8, x in [20, 200].
// Near x = 0..5 the two connectors overlap. The drivable area is the lanes' boxes and the
// intersection.
Map ForkIntersection(double lane3_speed_limit = 25.0);
// A lane (or connector) with a straight centreline from a to b (points every <= 2 m).
Lane SegmentLane(int id, const Vec2& a, const Vec2& b, int roadblock, double speed_limit,
                 bool is_connector);

// Ego state at the rear axle.
EgoState Ego(double time, double x, double y, double heading, double speed, double ax = 0.0);
// Rear-axle x such that the box centre is at `center_x` (heading 0).
double RearAxleForCenter(double center_x);

TrackedObject Object(int id, AgentType type, double x, double y, double heading, double speed,
                     double length = 4.5, double width = 2.0);

// `n` identical samples 0.1 s apart of `ego` with `objects`.
MetricInput StillSamples(const MapIndex* map, const EgoState& ego,
                         const std::vector<TrackedObject>& objects, int n = 3);

// The JSON file tests/evaluation/golden/<name> (made by the scripts beside it).
nlohmann::json ReadGolden(const std::string& name);

// A metric input with `n` samples of ego moving along +x at `speed` from rear-axle x0 on lane y,
// no objects.
MetricInput StraightDrive(const MapIndex* map, int n, double x0, double y, double speed);

// A scenario on StraightRoad(2): the expert drives lane 0 at `speed` from x = 0, with 20 history
// frames and `future_frames` frames from the start; a lead vehicle `lead_gap` m ahead (centre to
// centre) at `lead_speed` (no lead when lead_gap <= 0).
Scenario StraightScenario(double speed = 10.0, double lead_gap = 30.0, double lead_speed = 10.0,
                          int future_frames = 151);

}  // namespace g2dp::testing
