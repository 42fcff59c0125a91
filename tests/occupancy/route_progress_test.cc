#include "occupancy/route_progress.h"

#include <gtest/gtest.h>

#include "occupancy/log_input.h"
#include "tests/occupancy/scene_util.h"

namespace g2dp {
namespace {

class RouteProgressTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scenario_ = occupancy_test::StraightRoadScenario();
    input_ = LogPlannerInput(scenario_, scenario_.start_frame());
    input_.ego.pose = Pose2{0.0, 0.25, 0.0};  // route centreline on row j = 99
    RouteProgressMap map(grid_, options_);
    map.Compute(input_, &r_);
  }
  float R(int i, int j) const { return r_[j * grid_.size_x + i]; }
  // Column of ego-frame x.
  static int Col(double x) { return static_cast<int>((x + 50.0) / 0.5); }

  GridSpec grid_;
  RouteProgressOptions options_;
  Scenario scenario_;
  PlannerInput input_;
  std::vector<float> r_;
};

TEST_F(RouteProgressTest, ValuesFollowTheDocumentedFormula) {
  ASSERT_EQ(r_.size(), static_cast<size_t>(grid_.cells()));
  // On the route at the ego: R = 1 - min_attraction.
  EXPECT_NEAR(R(Col(0.0), 99), 1.0 - options_.min_attraction, 0.01);
  // Behind the ego the attraction stays at its minimum.
  EXPECT_NEAR(R(Col(-30.0), 99), 1.0 - options_.min_attraction, 0.01);
  // On the route 30 m ahead: A = 0.5 + 0.5 * 30 / 60 = 0.75.
  EXPECT_NEAR(R(Col(30.0), 99), 0.25, 0.01);
  // 2 m beside the route, 30 m ahead: L = 0.5, R = 1 - 0.5 * 0.75.
  EXPECT_NEAR(R(Col(30.0), 95), 1.0 - 0.5 * 0.75, 0.02);
  // At or beyond lateral_scale from the route: R = 1.
  EXPECT_NEAR(R(Col(30.0), 99 + 9), 1.0, 1e-6);
  EXPECT_NEAR(R(Col(30.0), 10), 1.0, 1e-6);
  // Beyond progress_range the route costs nothing (the grid ends at x = 50 < 60, so check 45 m).
  EXPECT_NEAR(R(Col(45.0), 99), 1.0 - (0.5 + 0.5 * 45.0 / 60.0), 0.01);
}

TEST_F(RouteProgressTest, CostFallsAheadAndRisesSideways) {
  for (int i = Col(0.0); i + 4 < grid_.size_x; i += 4) EXPECT_LT(R(i + 4, 99), R(i, 99));
  for (int j = 99; j < 99 + 8; ++j) EXPECT_LE(R(Col(20.0), j), R(Col(20.0), j + 1));
  for (float v : r_) {
    ASSERT_GE(v, 0.0f);
    ASSERT_LE(v, 1.0f);
  }
}

TEST_F(RouteProgressTest, ProgressFollowsTheRouteDirectionInARotatedEgoFrame) {
  // Ego facing backwards along the road: "ahead along the route" is ego -x.
  input_.ego.pose = Pose2{0.0, 0.25, kPi};
  RouteProgressMap map(grid_, options_);
  map.Compute(input_, &r_);
  // Global y = 0 is ego y = 0.25 now (row 100).
  EXPECT_LT(R(Col(-30.0), 100), R(Col(30.0), 100) - 0.2);
}

TEST_F(RouteProgressTest, NoRouteMeansCostOne) {
  input_.route = nullptr;
  RouteProgressMap map(grid_, options_);
  map.Compute(input_, &r_);
  for (float v : r_) ASSERT_EQ(v, 1.0f);
  RouteProgressOptions bad;
  bad.min_attraction = 2.0;
  EXPECT_THROW(RouteProgressMap(grid_, bad), std::invalid_argument);
}

}  // namespace
}  // namespace g2dp
