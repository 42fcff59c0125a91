// Road layouts, signal plans and lane paths: known answers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "scenarios/lane_path.h"
#include "scenarios/road_layout.h"
#include "scenarios/scenario_checks.h"

namespace g2dp {
namespace {

TEST(RoadLayout, StraightRoadLanesAndTopology) {
  RoadOptions o;
  o.lanes_forward = 3;
  o.lanes_backward = 2;
  o.length = 240.0;
  o.section_length = 80.0;
  o.lane_drop_section = 1;
  o.crosswalks = {100.0};
  const RoadLayout layout = BuildRoad(o);
  ASSERT_EQ(layout.forward.size(), 3u);
  EXPECT_EQ(layout.forward[0].size(), 3u);
  EXPECT_EQ(layout.forward[2].size(), 2u);  // the outer lane ended after section 1
  ASSERT_EQ(layout.dead_end_lanes.size(), 1u);
  EXPECT_EQ(layout.dead_end_lanes[0], layout.forward[1][2]);
  const Lane* l = layout.map.FindLane(layout.forward[0][1]);
  EXPECT_EQ(l->left_neighbor, layout.forward[0][0]);
  EXPECT_EQ(l->right_neighbor, layout.forward[0][2]);
  EXPECT_EQ(l->successors, std::vector<int>{layout.forward[1][1]});
  // Forward lane 0 centre at y = -1.75 (right of the reference line), backward lane 0 at +1.75.
  EXPECT_NEAR(l->centerline.points().front().y(), -5.25, 1e-9);
  EXPECT_NEAR(layout.map.FindLane(layout.backward[0][0])->centerline.points().front().y(), 1.75,
              1e-9);
  EXPECT_EQ(layout.map.crosswalks.size(), 1u);
  EXPECT_EQ(layout.crossings.size(), 1u);
  EXPECT_TRUE(layout.map.InDrivableArea({50.0, -10.0}));
  EXPECT_FALSE(layout.map.InDrivableArea({50.0, -12.0}));
}

TEST(RoadLayout, PickupDropoffZoneIsAMapLayer) {
  RoadOptions o;
  o.lanes_forward = 2;
  o.lanes_backward = 1;
  o.length = 300.0;
  o.pudo_begin = 100.0;
  o.pudo_length = 50.0;
  const RoadLayout layout = BuildRoad(o);
  ASSERT_EQ(layout.map.pickup_zones.size(), 1u);
  const Polygon& zone = layout.map.pickup_zones[0].polygon;
  // The zone covers the kerb lane (y in [-7, -3.5]) and the 3 m bay beyond it along [100, 150].
  EXPECT_TRUE(Contains(zone, {125.0, -5.25}));
  EXPECT_TRUE(Contains(zone, {125.0, -8.5}));
  EXPECT_FALSE(Contains(zone, {125.0, -1.75}));  // the inner lane
  EXPECT_FALSE(Contains(zone, {90.0, -5.25}));   // before the bay
  EXPECT_TRUE(layout.map.InDrivableArea({125.0, -8.5}));
  // No bay, no zone.
  o.pudo_begin = -1.0;
  EXPECT_TRUE(BuildRoad(o).map.pickup_zones.empty());
}

TEST(RoadLayout, CurvedRoadHeadingFollowsCurvature) {
  RoadOptions o;
  o.length = 400.0;
  o.curves = {{100.0, 100.0, 0.01, 20.0}};
  const RoadLayout layout = BuildRoad(o);
  // Heading gained = kappa x (held length + transition): 0.01 x (100 + 20) = 1.2 rad.
  EXPECT_NEAR(layout.RoadHeading(390.0), 1.2, 0.01);
}

TEST(RoadLayout, IntersectionConnectorsAndLights) {
  IntersectionOptions o;
  o.arms = 3;
  o.lanes_in = {2, 2, 2};
  o.lanes_out = {1, 1, 1};
  SignalPlan plan;
  plan.green = {10.0, 10.0, 10.0};
  RoadLayout layout = BuildIntersection(o, plan);
  layout.FillLightStates(171, 20, 0.1);
  int connectors = 0;
  for (const Lane& lane : layout.map.lanes) {
    if (!lane.is_connector) continue;
    ++connectors;
    EXPECT_EQ(lane.intersection_id, 1);
    EXPECT_EQ(lane.predecessors.size(), 1u);
    EXPECT_EQ(lane.successors.size(), 1u);
  }
  // Arm 0 (east): straight x2 + right; arm 1 (north): left + right; arm 2 (west): straight x2 +
  // left.
  EXPECT_EQ(connectors, 8);  // 3 + 2 + 3
  EXPECT_NE(layout.FindMovement(1, Turn::kLeft), nullptr);
  EXPECT_EQ(layout.FindMovement(1, Turn::kStraight), nullptr);
  ASSERT_FALSE(layout.map.traffic_lights.empty());
  for (const TrafficLight& light : layout.map.traffic_lights) EXPECT_EQ(light.states.size(), 171u);
}

// The smallest centreline radius of a right-turn connector, sampled every 0.25 m.
double SmallestRightTurnRadius(const RoadLayout& layout) {
  double smallest = 1e9;
  for (const RoadLayout::Movement& m : layout.movements) {
    if (m.turn != Turn::kRight) continue;
    const Polyline& line = layout.map.FindLane(m.connector)->centerline;
    for (double s = 0.0; s <= line.length(); s += 0.25) {
      smallest = std::min(smallest, 1.0 / std::max(1e-9, std::abs(line.CurvatureAt(s))));
    }
  }
  return smallest;
}

TEST(RoadLayout, RightTurnsKeepTheMinimumRadius) {
  // The core grows until the tightest right turn (outermost lanes) has min_turn_radius; the
  // quintic's radius per leg is 0.853, the layout assumes 0.85. With unequal lane counts in and
  // out the two legs differ and the turn comes out up to 12 % tighter.
  SignalPlan plan;
  plan.green = {10.0, 10.0, 10.0, 10.0};
  for (const auto& [in, out, crosswalks] : std::vector<std::tuple<int, int, bool>>{
           {1, 1, true}, {1, 1, false}, {3, 2, true}, {2, 1, false}}) {
    IntersectionOptions o;
    o.lanes_in.assign(4, in);
    o.lanes_out.assign(4, out);
    o.crosswalks = crosswalks;
    const double r15 = SmallestRightTurnRadius(BuildIntersection(o, plan));
    EXPECT_GE(r15, (in == out ? 0.97 : 0.88) * o.min_turn_radius)
        << in << " " << out << " " << crosswalks;
    EXPECT_LE(r15, 1.6 * o.min_turn_radius) << in << " " << out << " " << crosswalks;
    o.min_turn_radius = 0.0;  // the old core: crosswalk room only, right turns of 3 to 10 m
    EXPECT_LT(SmallestRightTurnRadius(BuildIntersection(o, plan)), 0.7 * r15);
  }
  IntersectionOptions bad;
  bad.min_turn_radius = -1.0;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("min_turn_radius"), std::string::npos) << error;
}

TEST(SignalPlan, SplitPhases) {
  SignalPlan plan;
  plan.green = {10.0, 8.0};
  plan.offset = 0.0;
  EXPECT_DOUBLE_EQ(plan.Cycle(), 10.0 + 8.0 + 2 * 4.5);
  EXPECT_EQ(plan.StateOf(0, 5.0), TrafficLightState::kGreen);
  EXPECT_EQ(plan.StateOf(0, 11.0), TrafficLightState::kYellow);
  EXPECT_EQ(plan.StateOf(0, 13.6), TrafficLightState::kRed);
  EXPECT_EQ(plan.StateOf(1, 5.0), TrafficLightState::kRed);
  EXPECT_EQ(plan.StateOf(1, 15.0), TrafficLightState::kGreen);
  EXPECT_NEAR(plan.NextGreen(1, 0.0), 14.5, 0.06);
}

TEST(LateralProfile, MinimumJerkRamp) {
  LateralProfile p;
  p.Reset(0.5);
  p.AddRamp(10.0, 20.0, 3.0);
  EXPECT_DOUBLE_EQ(p.Offset(0.0), 0.5);
  EXPECT_DOUBLE_EQ(p.Offset(20.0), 2.0);  // half way: q(0.5) = 0.5
  EXPECT_DOUBLE_EQ(p.Offset(40.0), 3.5);
  EXPECT_NEAR(p.Slope(20.0), 3.0 * 1.875 / 20.0, 1e-12);  // q'(0.5) = 1.875
  EXPECT_TRUE(p.Active(15.0));
  EXPECT_FALSE(p.Active(31.0));
  p.Compact(100.0);
  EXPECT_TRUE(p.ramps().empty());
  EXPECT_DOUBLE_EQ(p.Offset(0.0), 3.5);
}

}  // namespace
}  // namespace g2dp
