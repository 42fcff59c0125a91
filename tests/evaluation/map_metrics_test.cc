// drivable_area_compliance, driving_direction_compliance, progress along the expert route,
// ego_is_making_progress and speed_limit_compliance on straight roads.
#include <gtest/gtest.h>

#include "tests/evaluation/test_scenes.h"

namespace g2dp {
namespace {

using testing::Ego;

class MapMetricsTest : public ::testing::Test {
 protected:
  MapMetricsTest() : map_(testing::StraightRoad(2)), index_(map_) {}
  EgoGeometry Geo(const MetricInput& in) { return ComputeEgoGeometry(index_, in.vehicle, in.ego); }
  Map map_;
  MapIndex index_;
  const VehicleParameters v_;
};

// Ego on lane 1 (y = 0) with its right corners `outside` m beyond the road's right edge.
double DrivableScore(const MapIndex& index, double outside) {
  const VehicleParameters v;
  MetricInput in = testing::StraightDrive(&index, 5, 0.0, 0.0, 5.0);
  const double y = -0.5 * testing::kLaneWidth - outside + 0.5 * v.width;
  for (EgoState& e : in.ego) e.pose.y = y;
  return DrivableAreaCompliance(index, ComputeEgoGeometry(index, in.vehicle, in.ego));
}

TEST_F(MapMetricsTest, DrivableAreaThirtyCentimetreRule) {
  EXPECT_EQ(DrivableScore(index_, 0.0), 1.0);
  EXPECT_EQ(DrivableScore(index_, 0.29), 1.0);
  EXPECT_EQ(DrivableScore(index_, 0.31), 0.0);
}

TEST_F(MapMetricsTest, DrivableAreaBeyondLanesCounts) {
  // A shoulder: the drivable area extends 1 m beyond the lanes, so 0.5 m outside a lane is fine.
  Map wide = testing::StraightRoad(2);
  wide.drivable_area[0][0].y() -= 1.0;
  wide.drivable_area[0][1].y() -= 1.0;
  const MapIndex index(wide);
  EXPECT_EQ(DrivableScore(index, 0.5), 1.0);
  EXPECT_EQ(DrivableScore(index, 1.31), 0.0);
}

// Ego stands for 5 samples, backs up `per_step` m for `steps` samples, then stands again.
DrivingDirectionResult Backward(const MapIndex& index, double per_step, int steps) {
  MetricInput in;
  in.map = &index;
  double x = 50.0;
  for (int i = 0; i < 40; ++i) {
    if (i >= 5 && i < 5 + steps) x -= per_step;
    in.ego.push_back(Ego(0.1 * i, x, 0.0, 0.0, 0.0));
  }
  return DrivingDirectionCompliance(index, ComputeEgoGeometry(index, in.vehicle, in.ego), in.ego);
}

TEST_F(MapMetricsTest, DrivingDirectionTwoAndSixMetres) {
  DrivingDirectionResult r = Backward(index_, 0.19, 10);
  EXPECT_NEAR(r.max_backward, 1.9, 1e-9);
  EXPECT_EQ(r.score, 1.0);
  r = Backward(index_, 0.21, 10);
  EXPECT_NEAR(r.max_backward, 2.1, 1e-9);
  EXPECT_EQ(r.score, 0.5);
  r = Backward(index_, 0.59, 10);
  EXPECT_NEAR(r.max_backward, 5.9, 1e-9);
  EXPECT_EQ(r.score, 0.5);
  r = Backward(index_, 0.61, 10);
  EXPECT_EQ(r.score, 0.0);
}

TEST_F(MapMetricsTest, DrivingDirectionWindowHoldsElevenSteps) {
  // 20 steps of 0.18 m back: the 1 s window sums n + 1 = 11 per-step progresses (1.98 m).
  const DrivingDirectionResult r = Backward(index_, 0.18, 20);
  EXPECT_NEAR(r.max_backward, 11 * 0.18, 1e-9);
  EXPECT_EQ(r.score, 1.0);
  EXPECT_EQ(Backward(index_, 0.19, 20).score, 0.5);  // 2.09 m
}

TEST_F(MapMetricsTest, ProgressRatioAndMakingProgress) {
  std::vector<Vec2> expert;
  for (int i = 0; i <= 50; ++i) expert.emplace_back(10.0 + i, 0.0);
  const ExpertRoute route = BuildExpertRoute(index_, expert);
  EXPECT_NEAR(route.expert_progress, 50.0, 1e-9);
  auto ratio = [&](double ego_distance) {
    MetricInput in = testing::StraightDrive(&index_, 51, 10.0 - v_.rear_axle_to_center(), 0.0,
                                            ego_distance / 5.0);
    return ProgressAlongExpertRoute(index_, Geo(in), route);
  };
  EXPECT_NEAR(ratio(25.0).ratio, 0.5, 1e-9);
  EXPECT_EQ(ratio(25.0).making_progress, 1.0);
  EXPECT_NEAR(ratio(9.0).ratio, 0.18, 1e-9);
  EXPECT_EQ(ratio(9.0).making_progress, 0.0);
  EXPECT_NEAR(ratio(1.0).ratio, 2.0 / 50.0, 1e-9);  // below the 2 m floor
  EXPECT_EQ(ratio(80.0).ratio, 1.0);
}

TEST_F(MapMetricsTest, ProgressAcrossRoadblocks) {
  // Two roadblocks in a row (lane 1 then lane 2), expert from x = 80 to x = 130.
  Map map;
  map.lanes.push_back(testing::StraightLane(1, 0.0, 100.0, 0.0, 10, 15.0));
  map.lanes.push_back(testing::StraightLane(2, 100.0, 200.0, 0.0, 11, 15.0));
  map.lanes[0].successors = {2};
  map.lanes[1].predecessors = {1};
  map.drivable_area.push_back({{0, -1.75}, {200, -1.75}, {200, 1.75}, {0, 1.75}});
  map.BuildIndex();
  const MapIndex index(map);
  std::vector<Vec2> expert;
  for (int i = 0; i <= 50; ++i) expert.emplace_back(80.0 + i, 0.0);
  const ExpertRoute route = BuildExpertRoute(index, expert);
  ASSERT_EQ(route.roadblocks.size(), 2u);
  EXPECT_NEAR(route.expert_progress, 50.0, 1e-9);
}

TEST_F(MapMetricsTest, SpeedLimitOverspeedIntegral) {
  // Limit 15 m/s; 21 samples at 17 m/s: 1 - sum(2 dt) / (2.23 T), T = 2 s.
  MetricInput in = testing::StraightDrive(&index_, 21, 0.0, 0.0, 17.0);
  SpeedLimitResult r = SpeedLimitCompliance(index_, Geo(in), in.ego);
  EXPECT_NEAR(r.score, 1.0 - (21 * 2.0 * 0.1) / (2.23 * 2.0), 1e-9);
  EXPECT_NEAR(r.max_overspeed, 2.0, 1e-9);
  in = testing::StraightDrive(&index_, 21, 0.0, 0.0, 15.0);
  EXPECT_EQ(SpeedLimitCompliance(index_, Geo(in), in.ego).score, 1.0);
  in = testing::StraightDrive(&index_, 21, 0.0, 0.0, 25.0);
  EXPECT_EQ(SpeedLimitCompliance(index_, Geo(in), in.ego).score, 0.0);  // floored
}

TEST_F(MapMetricsTest, UnknownSpeedLimitIsNoViolation) {
  const Map map = testing::StraightRoad(2, -100, 300, 0.0);
  const MapIndex index(map);
  const MetricInput in = testing::StraightDrive(&index, 21, 0.0, 0.0, 40.0);
  EXPECT_EQ(
      SpeedLimitCompliance(index, ComputeEgoGeometry(index, in.vehicle, in.ego), in.ego).score,
      1.0);
}

TEST(ScenarioScoreTest, WeightsAndMultipliers) {
  MetricScores s;
  s.progress_along_route = 0.5;
  s.ttc_within_bound = 0.0;
  s.speed_limit_compliance = 1.0;
  s.comfort = 1.0;
  EXPECT_NEAR(ScenarioScore(s), (2.5 + 0 + 4 + 2) / 16.0, 1e-12);
  s.driving_direction_compliance = 0.5;
  EXPECT_NEAR(ScenarioScore(s), 0.5 * 8.5 / 16.0, 1e-12);
  s.no_at_fault_collisions = 0.0;
  EXPECT_EQ(ScenarioScore(s), 0.0);
}

}  // namespace
}  // namespace g2dp
