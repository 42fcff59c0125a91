// BevCanvas transforms and drawing primitives, and scenario renders.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "experiments/viz/bev_canvas.h"
#include "experiments/viz/render_scenario.h"

namespace g2dp {
namespace {

cv::Vec3b PixelAt(const BevCanvas& canvas, const Vec2& world) {
  const cv::Point2d p = canvas.ToPixel(world);
  return canvas.image().at<cv::Vec3b>(static_cast<int>(p.y), static_cast<int>(p.x));
}

bool IsColor(const cv::Vec3b& px, Color c, int tolerance = 2) {
  return std::abs(px[0] - c.b) <= tolerance && std::abs(px[1] - c.g) <= tolerance &&
         std::abs(px[2] - c.r) <= tolerance;
}

BevCanvas::Options View(Vec2 center, double size, double res) {
  BevCanvas::Options o;
  o.center = center;
  o.width_m = size;
  o.height_m = size;
  o.meters_per_pixel = res;
  return o;
}

TEST(BevCanvasTest, WorldToPixelTransform) {
  const BevCanvas canvas(View({10, 20}, 100, 0.1));
  EXPECT_EQ(canvas.width_px(), 1000);
  EXPECT_EQ(canvas.height_px(), 1000);
  const cv::Point2d c = canvas.ToPixel({10, 20});
  EXPECT_DOUBLE_EQ(c.x, 500.0);
  EXPECT_DOUBLE_EQ(c.y, 500.0);
  const cv::Point2d corner = canvas.ToPixel({-40, 70});  // top-left: y up in the image
  EXPECT_NEAR(corner.x, 0.0, 1e-9);
  EXPECT_NEAR(corner.y, 0.0, 1e-9);
  const Vec2 back = canvas.ToWorld(canvas.ToPixel({12.3, -4.5}));
  EXPECT_NEAR(back.x(), 12.3, 1e-9);
  EXPECT_NEAR(back.y(), -4.5, 1e-9);
  EXPECT_THROW(BevCanvas(View({0, 0}, 100, 0.0)), std::invalid_argument);
  EXPECT_THROW(BevCanvas(View({0, 0}, 1e5, 0.1)), std::invalid_argument);
}

TEST(BevCanvasTest, ScaleBarLengthsAreRound) {
  EXPECT_DOUBLE_EQ(ScaleBarLength(100.0), 20.0);
  EXPECT_DOUBLE_EQ(ScaleBarLength(37.0), 5.0);
  EXPECT_DOUBLE_EQ(ScaleBarLength(1000.0), 200.0);
  EXPECT_DOUBLE_EQ(ScaleBarLength(260.0), 50.0);
}

TEST(BevCanvasTest, BoxesAndPolygonsLandWhereTheWorldSays) {
  BevCanvas canvas(View({0, 0}, 40, 0.1));
  const Color red{200, 30, 30};
  const Color ink{0, 0, 0};
  canvas.DrawBox(OrientedBox{Vec2(5, 5), kPi / 2, 4.0, 2.0}, red, ink);
  EXPECT_TRUE(IsColor(PixelAt(canvas, {5.5, 4.0}), red));  // inside: 1 m across, 2 m along
  EXPECT_TRUE(IsColor(PixelAt(canvas, {7.0, 5.0}), Color{245, 245, 245}));  // outside
  const Color green{20, 180, 40};
  canvas.FillPolygon({{-10, -10}, {-5, -10}, {-5, -5}}, green);
  EXPECT_TRUE(IsColor(PixelAt(canvas, {-6, -9}), green));
  EXPECT_FALSE(IsColor(PixelAt(canvas, {-9, -6}), green));  // other side of the diagonal
  // Half-transparent fill blends: 0.5 * 245 + 0.5 * 45.
  canvas.FillPolygon({{10, -10}, {15, -10}, {15, -5}, {10, -5}}, Color{45, 45, 45}, 0.5);
  EXPECT_TRUE(IsColor(PixelAt(canvas, {12, -7}), Color{145, 145, 145}));
}

TEST(BevCanvasTest, HeatmapPlacesCellsAndHonoursTransparency) {
  BevCanvas canvas(View({0, 0}, 20, 0.1));
  // 2 x 2 grid of 4 m cells in a frame rotated by 90 degrees at (2, 2): local (x, y) -> world
  // (2 - y, 2 + x). Cell (row r, col c) centre local (c * 4, -r * 4).
  const float values[4] = {1.0f, 0.0f, 0.5f, -1.0f};
  GridPlacement placement;
  placement.frame = Pose2{2, 2, kPi / 2};
  placement.col_step = 4.0;
  placement.row_step = -4.0;
  HeatmapStyle style;
  style.alpha = 1.0;
  style.transparent_below = -0.5;
  canvas.DrawHeatmap(values, 2, 2, placement, style);
  cv::Mat lut_in(1, 256, CV_8UC1);
  for (int i = 0; i < 256; ++i) lut_in.at<unsigned char>(i) = i;
  cv::Mat lut;
  cv::applyColorMap(lut_in, lut, style.colormap);
  const cv::Vec3b hot = lut.at<cv::Vec3b>(255);
  const cv::Vec3b cold = lut.at<cv::Vec3b>(0);
  EXPECT_EQ(PixelAt(canvas, {2.3, 2.3}), hot);   // cell (0, 0) -> world (2, 2)
  EXPECT_EQ(PixelAt(canvas, {2.3, 6.3}), cold);  // cell (0, 1) -> local (4, 0) -> (2, 6)
  EXPECT_EQ(PixelAt(canvas, {6.3, 2.3}), lut.at<cv::Vec3b>(127));           // cell (1, 0) = 0.5
  EXPECT_TRUE(IsColor(PixelAt(canvas, {6.3, 6.3}), Color{245, 245, 245}));  // -1: transparent
  EXPECT_TRUE(IsColor(PixelAt(canvas, {-6, -6}), Color{245, 245, 245}));    // off the grid
  HeatmapStyle bad;
  bad.max_value = bad.min_value;
  EXPECT_THROW(canvas.DrawHeatmap(values, 2, 2, placement, bad), std::invalid_argument);
}

TEST(RenderScenarioTest, FittedViewContainsEgoAndGoal) {
  Scenario s;
  s.id = "tiny";
  s.history_frames = 0;
  s.num_frames = 1;
  s.ego_initial.pose = Pose2{100, 50, 0};
  s.route.goal = Pose2{160, 50, 0};
  RenderScenarioOptions options;
  const BevCanvas::Options view = FitScenarioView(s, options);
  EXPECT_NEAR(view.center.x(), 130.0, 1e-9);
  EXPECT_NEAR(view.width_m, 90.0, 1e-9);  // 60 m span + 2 x 15 m padding
  options.max_view_m = 61.0;              // clamped: centred on the ego
  const BevCanvas::Options clamped = FitScenarioView(s, options);
  EXPECT_NEAR(clamped.center.x(), 100.0, 1e-9);
  const cv::Mat image = RenderScenario(s, options);
  EXPECT_EQ(image.cols, static_cast<int>(std::lround(61.0 / 0.15)));
  options.future_s = -1;
  EXPECT_THROW(RenderScenario(s, options), std::invalid_argument);
}

}  // namespace
}  // namespace g2dp
