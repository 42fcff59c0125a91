// Hand-made scenarios for the scenario tests, and a field-by-field comparison.
#pragma once

#include "core/scenario.h"

namespace g2dp {
namespace testing_util {

// A scenario that uses every feature of the format: a two-lane road (lanes 1 and 2, neighbours)
// into an intersection (polygon id 1) with a left-turn connector 3 (traffic light 7, per-frame
// states) and a straight connector 6, exit lanes 4 and 5, a crosswalk and a walkway, drivable-area
// polygons, agents of all four types (one appearing mid-scenario), an expert log at 5 m/s along
// lane 1, the route 1 -> 3 -> 4 with a goal region, tags and an odd seed. The ego starts at
// (10, -1.75) heading +x, 30 frames of history (dt 0.1) and 61 frames in all.
Scenario MakeRichScenario();

// EXPECT_EQ on every field of the two scenarios (doubles compared exactly).
void ExpectScenariosEqual(const Scenario& a, const Scenario& b);

}  // namespace testing_util
}  // namespace g2dp
