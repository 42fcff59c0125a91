#include "occupancy/bev_rasterizer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "occupancy/grid_painter.h"
#include "occupancy/log_input.h"
#include "tests/occupancy/scene_util.h"

namespace g2dp {
namespace {

using occupancy_test::EgoOnlyInput;
using occupancy_test::Observed;

// Checks that plane cells whose centres are inside the ego-frame rectangle (centre, heading,
// length, width) by more than `margin` are 1 and those outside by more than `margin` are 0.
void ExpectBox(const GridSpec& g, const float* plane, Vec2 center, double heading, double length,
               double width, double margin) {
  int inside = 0;
  for (int j = 0; j < g.size_y; ++j) {
    for (int i = 0; i < g.size_x; ++i) {
      const Vec2 d = Vec2(g.CellCenterX(i), g.CellCenterY(j)) - center;
      const double u = std::abs(d.x() * std::cos(heading) + d.y() * std::sin(heading));
      const double v = std::abs(-d.x() * std::sin(heading) + d.y() * std::cos(heading));
      const float value = plane[j * g.size_x + i];
      if (u < 0.5 * length - margin && v < 0.5 * width - margin) {
        EXPECT_EQ(value, 1.0f) << "cell " << i << "," << j << " should be covered";
        ++inside;
      } else if (u > 0.5 * length + margin || v > 0.5 * width + margin) {
        EXPECT_EQ(value, 0.0f) << "cell " << i << "," << j << " should be free";
      }
    }
  }
  EXPECT_GT(inside, 0);
}

TEST(BevRasterizerTest, AgentFootprintLandsAtItsEgoFrameCellsWithItsOrientation) {
  BevRasterOptions options;  // 200 x 200 at 0.5 m, ego in the centre
  BevRasterizer rasterizer(options);
  // Ego at (10, 5) facing +y (global): ego-frame x is global +y, ego-frame y is global -x.
  PlannerInput input = EgoOnlyInput(Pose2{10.0, 5.0, kPi / 2});
  // A car 12 m ahead of the ego and 3 m to its left, aligned with the ego.
  input.agents.push_back(Observed(1, AgentType::kVehicle, 10.0 - 3.0, 5.0 + 12.0, kPi / 2, 0, 0));
  // A car 20 m behind, turned 90 degrees relative to the ego (facing global -x).
  input.agents.push_back(Observed(2, AgentType::kVehicle, 10.0, 5.0 - 20.0, kPi, 0, 0));
  BevRasters rasters;
  rasterizer.Rasterize(input, &rasters);
  ASSERT_EQ(rasters.dynamic_history.size(), 4u * 5u * 40000u);
  const int now = options.history_frames - 1;
  const float* plane = rasters.DynamicPlane(static_cast<int>(AgentType::kVehicle), now);
  const GridSpec& g = options.grid;
  EXPECT_EQ(plane[104 * g.size_x + 124], 1.0f);  // (12.25, 2.25): inside car 1
  EXPECT_EQ(plane[100 * g.size_x + 124], 0.0f);  // (12.25, 0.25): right of car 1
  // Car 2: centre (-20, 0) in the ego frame, long axis along ego y.
  EXPECT_EQ(rasters.DynamicAt(0, now, 59, 100), 1.0f);  // x = -20.25, y = 0.25
  EXPECT_EQ(rasters.DynamicAt(0, now, 59, 103), 1.0f);  // y = 1.75 (inside half-length 2.25)
  EXPECT_EQ(rasters.DynamicAt(0, now, 57, 100), 0.0f);  // x = -21.25 (outside half-width 1)
  EXPECT_EQ(rasters.DynamicAt(0, now, 59, 106), 0.0f);  // y = 3.25
  // Car 1: long axis along ego x.
  EXPECT_EQ(rasters.DynamicAt(0, now, 127, 106), 1.0f);  // x = 13.75, y = 3.25
  EXPECT_EQ(rasters.DynamicAt(0, now, 124, 108), 0.0f);  // y = 4.25
  // Other channels are empty.
  for (int c = 1; c < kNumDynamicChannels; ++c) {
    for (int v = 0; v < g.cells(); ++v) ASSERT_EQ(rasters.DynamicPlane(c, now)[v], 0.0f);
  }
}

TEST(BevRasterizerTest, SubPixelBoxMatchesCellCentresExactly) {
  BevRasterOptions options;
  options.grid.size_x = options.grid.size_y = 80;
  options.grid.resolution = 0.25;
  options.grid.origin_x = options.grid.origin_y = -10.0;
  BevRasterizer rasterizer(options);
  PlannerInput input = EgoOnlyInput(Pose2{0, 0, 0});
  input.agents.push_back(Observed(1, AgentType::kPedestrian, 1.3, -2.1, 0.4, 0, 0, 3.0, 1.6));
  BevRasters rasters;
  rasterizer.Rasterize(input, &rasters);
  const float* plane = rasters.DynamicPlane(static_cast<int>(AgentType::kPedestrian), 4);
  // A rotated box: exactly the cells whose centre is inside.
  ExpectBox(options.grid, plane, Vec2(1.3, -2.1), 0.4, 3.0, 1.6, 1e-9);
}

TEST(BevRasterizerTest, HistoryPlanesHoldTheOlderPositions) {
  BevRasterOptions options;
  BevRasterizer rasterizer(options);
  PlannerInput input = EgoOnlyInput(Pose2{0, 0, 0});
  // Moving +x at 10 m/s: 0.5 s between planes is 5 m, i.e. 10 cells.
  input.agents.push_back(Observed(1, AgentType::kBicycle, 20.0, 0.0, 0.0, 10.0, 0.0, 1.8, 0.6));
  BevRasters rasters;
  rasterizer.Rasterize(input, &rasters);
  const int bike = static_cast<int>(AgentType::kBicycle);
  for (int k = 0; k < options.history_frames; ++k) {
    const double x = 20.0 - 5.0 * (options.history_frames - 1 - k);
    const int i = static_cast<int>((x + 50.0) / 0.5);  // the cell whose centre is x + 0.25
    EXPECT_EQ(rasters.DynamicAt(bike, k, i, 100), 1.0f) << "plane " << k;
    EXPECT_EQ(rasters.DynamicAt(bike, k, i + 4, 100), 0.0f) << "plane " << k;
  }
}

TEST(BevRasterizerTest, StaticMapChannels) {
  Scenario scenario = occupancy_test::StraightRoadScenario();
  scenario.map = occupancy_test::StraightRoad(scenario.num_frames, /*red_from=*/25);
  BevRasterOptions options;
  BevRasterizer rasterizer(options);
  // Ego at the start (x = 0), 0.25 m left of lane 1's centre so that y = 0 is a cell centre row.
  PlannerInput input = LogPlannerInput(scenario, scenario.start_frame());
  input.ego.pose = Pose2{0.0, 0.25, 0.0};
  BevRasters rasters;
  rasterizer.Rasterize(input, &rasters);
  // Row j = 99 has centre y = -0.25 (global 0): lane 1's centreline.
  EXPECT_EQ(rasters.StaticAt(kLaneCenterline, 120, 99), 1.0f);
  EXPECT_EQ(rasters.StaticAt(kLaneCenterline, 120, 95), 0.0f);
  EXPECT_EQ(rasters.StaticAt(kLaneDirectionCos, 120, 97), 1.0f);
  EXPECT_EQ(rasters.StaticAt(kLaneDirectionSin, 120, 97), 0.0f);
  EXPECT_EQ(rasters.StaticAt(kDrivableArea, 120, 97), 1.0f);
  EXPECT_EQ(rasters.StaticAt(kDrivableArea, 120, 80), 0.0f);  // y = -9.75: off road
  EXPECT_EQ(rasters.StaticAt(kLaneDirectionCos, 120, 80), 0.0f);
  // Boundary of lane 1's right edge at global y = -1.75 -> ego y = -2.0: row j = 95.5, one of
  // rows 95 / 96 is drawn.
  EXPECT_EQ(
      std::max(rasters.StaticAt(kLaneBoundary, 120, 95), rasters.StaticAt(kLaneBoundary, 120, 96)),
      1.0f);
  // Crosswalk x in [30, 34] -> columns 160..167; route is lane 1 only.
  EXPECT_EQ(rasters.StaticAt(kCrosswalk, 164, 100), 1.0f);
  EXPECT_EQ(rasters.StaticAt(kCrosswalk, 150, 100), 0.0f);
  EXPECT_EQ(rasters.StaticAt(kRoute, 120, 98), 1.0f);
  EXPECT_EQ(rasters.StaticAt(kRoute, 120, 106), 0.0f);  // lane 2 (global y = 3.5)
  EXPECT_EQ(rasters.StaticAt(kDrivableArea, 120, 106), 1.0f);
  // Light is green at the start frame (20 < 25): no stop line.
  for (int c = 0; c < options.grid.cells(); ++c)
    ASSERT_EQ(rasters.static_map[kRedStopLine * 40000 + c], 0.0f);
  input.frame = 30;
  rasterizer.Rasterize(input, &rasters);
  // x = 28 lies between columns 155 and 156.
  EXPECT_EQ(
      std::max(rasters.StaticAt(kRedStopLine, 155, 99), rasters.StaticAt(kRedStopLine, 156, 99)),
      1.0f);
  EXPECT_EQ(rasters.StaticAt(kRedStopLine, 156, 110), 0.0f);
}

TEST(BevRasterizerTest, LaneDirectionIsRelativeToTheEgoHeading) {
  const Scenario scenario = occupancy_test::StraightRoadScenario();
  BevRasterizer rasterizer{BevRasterOptions{}};
  PlannerInput input = LogPlannerInput(scenario, scenario.start_frame());
  input.ego.pose = Pose2{0.0, 0.0, kPi / 2};  // facing across the road (global +y)
  BevRasters rasters;
  rasterizer.Rasterize(input, &rasters);
  // The lane runs along ego -y: relative heading -90 degrees. A cell 10 m along ego -y is on
  // lane 1.
  const int i = 100, j = 80;  // ego (0.25, -9.75) = global (9.75, 0.25)
  EXPECT_NEAR(rasters.StaticAt(kLaneDirectionCos, i, j), 0.0, 1e-6);
  EXPECT_NEAR(rasters.StaticAt(kLaneDirectionSin, i, j), -1.0, 1e-6);
}

// The lane-direction planes, drawn once per segment as an index, equal drawing every segment's cos
// and sin into the two planes in map order, on a map where a diagonal lane crosses the road (the
// later lane's band over the earlier ones).
TEST(BevRasterizerTest, LaneDirectionsEqualDrawingEachSegmentIntoBothPlanes) {
  Scenario scenario = occupancy_test::StraightRoadScenario();
  Lane diagonal;
  diagonal.id = 7;
  diagonal.width = 4.0;
  std::vector<Vec2> c;
  for (int n = 0; n <= 40; ++n) c.push_back(Vec2(-30.0 + 1.5 * n, -25.0 + 1.2 * n + 0.01 * n * n));
  diagonal.centerline = Polyline(c);
  scenario.map.lanes.push_back(diagonal);
  scenario.map.BuildIndex();
  PlannerInput input = LogPlannerInput(scenario, scenario.start_frame());
  input.ego.pose = Pose2{3.0, 0.7, 0.3};
  BevRasterOptions options;
  BevRasters rasters;
  BevRasterizer(options).Rasterize(input, &rasters);

  const GridSpec& g = options.grid;
  std::vector<float> cos_plane(g.cells(), 0.0f), sin_plane(g.cells(), 0.0f);
  GridPainter painter(g, input.ego.pose, options.shift_bits);
  cv::Mat cos_image = painter.Wrap(cos_plane.data()), sin_image = painter.Wrap(sin_plane.data());
  for (const Lane& lane : scenario.map.lanes) {
    if (!painter.MayTouch(lane.centerline.points(), lane.width)) continue;
    const std::vector<Vec2>& pts = lane.centerline.points();
    for (size_t k = 0; k + 1 < pts.size(); ++k) {
      const Vec2 d = pts[k + 1] - pts[k];
      const double rel = std::atan2(d.y(), d.x()) - input.ego.pose.heading;
      painter.DrawSegment(cos_image, pts[k], pts[k + 1], std::cos(rel), lane.width);
      painter.DrawSegment(sin_image, pts[k], pts[k + 1], std::sin(rel), lane.width);
    }
  }
  int drawn = 0, crossed = 0;
  for (int cell = 0; cell < g.cells(); ++cell) {
    ASSERT_EQ(rasters.static_map[kLaneDirectionCos * g.cells() + cell], cos_plane[cell]) << cell;
    ASSERT_EQ(rasters.static_map[kLaneDirectionSin * g.cells() + cell], sin_plane[cell]) << cell;
    drawn += cos_plane[cell] != 0.0f;
    crossed += sin_plane[cell] > 0.3f;  // the diagonal lane's cells (the road's are near -0.3)
  }
  EXPECT_GT(drawn, 2000);
  EXPECT_GT(crossed, 300);
}

// RasterizeInto writes the planes of Rasterize in place, dynamic then static, over whatever the
// buffer held.
TEST(BevRasterizerTest, RasterizeIntoWritesTheSamePlanesInPlace) {
  const Scenario scenario = occupancy_test::StraightRoadScenario();
  PlannerInput input = LogPlannerInput(scenario, scenario.start_frame());
  input.agents.push_back(Observed(3, AgentType::kVehicle, 12.0, 3.5, 0.1, 6.0, 0.5));
  input.agents.push_back(Observed(4, AgentType::kPedestrian, 20.0, -4.0, 1.5, 0.0, 1.2, 0.6, 0.6));
  const BevRasterizer rasterizer{BevRasterOptions{}};
  BevRasters rasters;
  rasterizer.Rasterize(input, &rasters);
  std::vector<float> planes(rasters.dynamic_history.size() + rasters.static_map.size(), 7.0f);
  rasterizer.RasterizeInto(input, planes.data());
  std::vector<float> expected = rasters.dynamic_history;
  expected.insert(expected.end(), rasters.static_map.begin(), rasters.static_map.end());
  ASSERT_EQ(planes, expected);
  EXPECT_GT(std::count(rasters.dynamic_history.begin(), rasters.dynamic_history.end(), 1.0f), 40);
}

TEST(BevRasterizerTest, PaperGridAndInvalidOptions) {
  BevRasterOptions options;
  options.grid.size_x = options.grid.size_y = 400;
  options.grid.resolution = 0.25;
  BevRasterizer rasterizer(options);
  PlannerInput input = EgoOnlyInput(Pose2{0, 0, 0});
  input.agents.push_back(Observed(1, AgentType::kVehicle, 5.0, 0.0, 0.0, 0, 0));
  BevRasters rasters;
  rasterizer.Rasterize(input, &rasters);
  EXPECT_EQ(rasters.DynamicAt(0, 4, 220, 200), 1.0f);  // x = 5.125, y = 0.125
  options.history_frames = 0;
  EXPECT_THROW(BevRasterizer{options}, std::invalid_argument);
}

}  // namespace
}  // namespace g2dp
