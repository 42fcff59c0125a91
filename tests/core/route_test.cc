// ContinuedRoute: the route a planner is shown, run on past its last lane.
#include <gtest/gtest.h>

#include "core/scenario.h"

namespace g2dp {
namespace {

Lane StraightLane(int id, Vec2 from, Vec2 to, std::vector<int> successors) {
  Lane lane;
  lane.id = id;
  lane.centerline = Polyline({from, to});
  lane.width = 3.5;
  lane.successors = std::move(successors);
  return lane;
}

// 1 (0..50 m east) -> fork: 2 straight on (50..90), 3 bending left (heading 45 deg), then
// 2 -> 4 (90..150) -> end of the map; 3 -> 1 closes a loop.
Map Fork() {
  Map map;
  map.lanes = {StraightLane(1, {0, 0}, {50, 0}, {3, 2}), StraightLane(2, {50, 0}, {90, 0}, {4}),
               StraightLane(3, {50, 0}, {80, 30}, {1}), StraightLane(4, {90, 0}, {150, 0}, {})};
  map.BuildIndex();
  return map;
}

Route RouteOf(std::vector<int> lanes) {
  Route route;
  route.lane_ids = std::move(lanes);
  route.goal = Pose2{40, 0, 0};
  return route;
}

TEST(ContinuedRouteTest, GoesStraightOnAtAForkUntilTheLengthIsReached) {
  const Route out = ContinuedRoute(Fork(), RouteOf({1}), 30.0);
  EXPECT_EQ(out.lane_ids, (std::vector<int>{1, 2}));  // 40 m of lane 2 covers 30 m
  EXPECT_DOUBLE_EQ(out.goal.x, 40.0);                 // the goal is the route's
  EXPECT_EQ(ContinuedRoute(Fork(), RouteOf({1}), 41.0).lane_ids, (std::vector<int>{1, 2, 4}));
}

TEST(ContinuedRouteTest, StopsWhereTheMapEnds) {
  EXPECT_EQ(ContinuedRoute(Fork(), RouteOf({1}), 1000.0).lane_ids, (std::vector<int>{1, 2, 4}));
}

TEST(ContinuedRouteTest, NeverRepeatsALane) {
  // From lane 3 the only successor is lane 1, whose straight-on successor 3 is already taken.
  EXPECT_EQ(ContinuedRoute(Fork(), RouteOf({3}), 1000.0).lane_ids, (std::vector<int>{3, 1, 2, 4}));
}

TEST(ContinuedRouteTest, ZeroLengthOrUnknownLaneLeavesTheRoute) {
  EXPECT_EQ(ContinuedRoute(Fork(), RouteOf({1}), 0.0).lane_ids, (std::vector<int>{1}));
  EXPECT_EQ(ContinuedRoute(Fork(), RouteOf({99}), 100.0).lane_ids, (std::vector<int>{99}));
  EXPECT_TRUE(ContinuedRoute(Fork(), RouteOf({}), 100.0).lane_ids.empty());
}

}  // namespace
}  // namespace g2dp
