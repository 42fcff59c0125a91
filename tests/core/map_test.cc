// Lane polygons, lane lookup, drivable area and traffic lights.
#include "core/map.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "core/planner.h"

namespace g2dp {
namespace {

// Lane 1 runs east along y = 0, lane 2 runs west along y = 4; both 4 m wide.
Map TwoWayRoad() {
  Map map;
  Lane east;
  east.id = 1;
  east.centerline = Polyline({{0, 0}, {50, 0}});
  east.width = 4.0;
  Lane west;
  west.id = 2;
  west.centerline = Polyline({{50, 4}, {0, 4}});
  west.width = 4.0;
  map.lanes = {east, west};
  map.drivable_area = {{{0, -2}, {50, -2}, {50, 6}, {0, 6}}};
  TrafficLight light;
  light.id = 7;
  light.lane_ids = {1};
  light.states = {TrafficLightState::kRed, TrafficLightState::kGreen};
  map.traffic_lights = {light};
  map.BuildIndex();
  return map;
}

TEST(LaneTest, AsPolygonFromBoundaries) {
  Lane lane;
  lane.left_boundary = {{0, 1}, {5, 1}};
  lane.right_boundary = {{0, -1}, {5, -1}};
  const Polygon polygon = lane.AsPolygon();
  ASSERT_EQ(polygon.size(), 4u);
  EXPECT_TRUE(polygon[0].isApprox(Vec2(0, 1)));
  EXPECT_TRUE(polygon[1].isApprox(Vec2(5, 1)));
  EXPECT_TRUE(polygon[2].isApprox(Vec2(5, -1)));
  EXPECT_TRUE(polygon[3].isApprox(Vec2(0, -1)));
  EXPECT_NEAR(std::abs(SignedArea(polygon)), 10.0, 1e-12);
}

TEST(LaneTest, AsPolygonFromCenterlineAndWidthWhenNoBoundaries) {
  const Map map = TwoWayRoad();
  EXPECT_NEAR(std::abs(SignedArea(map.lanes[0].AsPolygon())), 200.0, 1e-9);
  EXPECT_TRUE(Contains(map.lanes[0].AsPolygon(), Vec2(25, 1.9)));
  EXPECT_FALSE(Contains(map.lanes[0].AsPolygon(), Vec2(25, 2.1)));
}

TEST(MapTest, FindLane) {
  Map map = TwoWayRoad();
  ASSERT_NE(map.FindLane(2), nullptr);
  EXPECT_EQ(map.FindLane(2)->id, 2);
  EXPECT_EQ(map.FindLane(99), nullptr);
  std::swap(map.lanes[0], map.lanes[1]);  // stale index still answers correctly
  ASSERT_NE(map.FindLane(1), nullptr);
  EXPECT_EQ(map.FindLane(1)->id, 1);
}

TEST(MapTest, LanesContaining) {
  const Map map = TwoWayRoad();
  EXPECT_EQ(map.LanesContaining({10, 1}), std::vector<int>({1}));
  EXPECT_EQ(map.LanesContaining({10, 3}), std::vector<int>({2}));
  EXPECT_EQ(map.LanesContaining({10, 2}), std::vector<int>({1, 2}));  // shared boundary
  EXPECT_TRUE(map.LanesContaining({10, 9}).empty());
  Map unindexed = TwoWayRoad();
  unindexed.lanes.push_back(unindexed.lanes[0]);  // index now stale: computed on the fly
  unindexed.lanes.back().id = 5;
  EXPECT_EQ(unindexed.LanesContaining({10, 1}), std::vector<int>({1, 5}));
  unindexed.BuildIndex();
  EXPECT_EQ(unindexed.LanesContaining({10, 1}), std::vector<int>({1, 5}));
}

TEST(MapTest, NearestLanePrefersAgreeingHeading) {
  const Map map = TwoWayRoad();
  EXPECT_EQ(map.NearestLane({10, 2.2}, 0.0), 1);  // closer to lane 2 but heading east
  EXPECT_EQ(map.NearestLane({10, 1.8}, kPi), 2);
  EXPECT_EQ(map.NearestLane({10, 0.5}, 0.1), 1);
  EXPECT_EQ(map.NearestLane({10, 20}, 0.0), -1);
  EXPECT_EQ(map.NearestLane({10, 20}, 0.0, 30.0), 1);
  EXPECT_EQ(map.NearestLane({10, 20}, kPi, 30.0), 2);
}

TEST(MapTest, DrivableArea) {
  const Map map = TwoWayRoad();
  EXPECT_TRUE(map.InDrivableArea({10, 5}));
  EXPECT_TRUE(map.InDrivableArea({10, 6}));
  EXPECT_FALSE(map.InDrivableArea({10, 7}));
  EXPECT_DOUBLE_EQ(map.DistanceToDrivableArea({10, 5}), 0.0);
  EXPECT_NEAR(map.DistanceToDrivableArea({10, 9}), 3.0, 1e-12);
  EXPECT_TRUE(std::isinf(Map().DistanceToDrivableArea({0, 0})));
}

TEST(MapTest, LightState) {
  const Map map = TwoWayRoad();
  EXPECT_EQ(map.LightState(1, 0), TrafficLightState::kRed);
  EXPECT_EQ(map.LightState(1, 1), TrafficLightState::kGreen);
  EXPECT_EQ(map.LightState(1, 40), TrafficLightState::kGreen);  // clamped to the last frame
  EXPECT_EQ(map.LightState(2, 0), TrafficLightState::kUnknown);
  PlannerInput input;
  EXPECT_EQ(input.LightState(1), TrafficLightState::kUnknown);  // no map
  input.map = &map;
  input.frame = 0;
  EXPECT_EQ(input.LightState(1), TrafficLightState::kRed);
  input.frame = 1;
  EXPECT_EQ(input.LightState(1), TrafficLightState::kGreen);
}

TEST(MapTest, TrafficLightStringsRoundTripAndRejectUnknown) {
  for (TrafficLightState s : {TrafficLightState::kUnknown, TrafficLightState::kGreen,
                              TrafficLightState::kYellow, TrafficLightState::kRed}) {
    EXPECT_EQ(StringToTrafficLightState(TrafficLightStateToString(s)), s);
  }
  EXPECT_STREQ(TrafficLightStateToString(TrafficLightState::kRed), "red");
  try {
    StringToTrafficLightState("gren");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'gren'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("did you mean 'green'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace g2dp
