#include "occupancy/grid_painter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

namespace g2dp {
namespace {

// The plain even-odd scanline: every edge is tested on every row (what FillPixelPolygon computed
// before it kept a list of the edges crossing each row).
void ReferenceFill(cv::Mat& image, const std::vector<cv::Point2d>& polygon, float value) {
  if (polygon.size() < 3) return;
  double v_min = polygon[0].y, v_max = polygon[0].y;
  for (const cv::Point2d& p : polygon) {
    v_min = std::min(v_min, p.y);
    v_max = std::max(v_max, p.y);
  }
  const int j0 = std::max(0, static_cast<int>(std::ceil(v_min)));
  const int j1 = std::min(image.rows - 1, static_cast<int>(std::ceil(v_max)) - 1);
  const size_t n = polygon.size();
  std::vector<double> crossings;
  for (int j = j0; j <= j1; ++j) {
    const double y = j;
    crossings.clear();
    for (size_t k = 0; k < n; ++k) {
      const cv::Point2d& a = polygon[k];
      const cv::Point2d& b = polygon[(k + 1) % n];
      if ((a.y <= y && y < b.y) || (b.y <= y && y < a.y)) {
        crossings.push_back(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
      }
    }
    std::sort(crossings.begin(), crossings.end());
    float* row = image.ptr<float>(j);
    for (size_t k = 0; k + 1 < crossings.size(); k += 2) {
      const double lo = std::max(crossings[k], -1.0);
      const double hi = std::min(crossings[k + 1], static_cast<double>(image.cols));
      for (int i = std::max(0, static_cast<int>(std::ceil(lo)));
           i < std::min(image.cols, static_cast<int>(std::ceil(hi))); ++i) {
        row[i] = value;
      }
    }
  }
}

TEST(GridPainterTest, PolygonFillEqualsThePlainScanlineCellForCell) {
  GridSpec grid;
  grid.size_x = 60;
  grid.size_y = 50;
  GridPainter painter(grid, Pose2{0.0, 0.0, 0.0}, 3);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coordinate(-15.0, 75.0);
  std::uniform_int_distribution<int> vertices(3, 40);
  std::bernoulli_distribution on_a_row(0.3);
  int filled = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<cv::Point2d> polygon(vertices(rng));
    for (cv::Point2d& p : polygon) {
      p = {coordinate(rng), coordinate(rng)};
      if (on_a_row(rng)) p.y = std::round(p.y);  // vertices and horizontal edges on centre rows
    }
    cv::Mat expected(grid.size_y, grid.size_x, CV_32F, cv::Scalar(0.0));
    cv::Mat actual = expected.clone();
    ReferenceFill(expected, polygon, 1.0f);
    painter.FillPixelPolygon(actual, polygon, 1.0f);
    ASSERT_EQ(cv::countNonZero(expected != actual), 0) << "trial " << trial;
    filled += cv::countNonZero(expected);
  }
  EXPECT_GT(filled, 10000);  // the polygons covered cells, inside and at the grid's edges
}

TEST(GridPainterTest, PolygonOutsideOrDegenerateFillsNothing) {
  GridSpec grid;
  GridPainter painter(grid, Pose2{0.0, 0.0, 0.0}, 3);
  cv::Mat image(grid.size_y, grid.size_x, CV_32F, cv::Scalar(0.0));
  painter.FillPixelPolygon(image, {{-10, -10}, {-5, -10}, {-5, -5}}, 1.0f);     // above row 0
  painter.FillPixelPolygon(image, {{10, 300}, {20, 300}, {20, 310}}, 1.0f);     // below the grid
  painter.FillPixelPolygon(image, {{10, 10.5}, {20, 10.5}, {30, 10.5}}, 1.0f);  // no area
  painter.FillPixelPolygon(image, {{10, 10}, {20, 20}}, 1.0f);                  // two vertices
  EXPECT_EQ(cv::countNonZero(image), 0);
}

// Lines leave out the segments too far outside the grid to paint a cell: the cells equal those of
// drawing every segment with OpenCV, for random polylines that wander in and out of the grid at
// thicknesses of 1 to 9 cells, a rotated ego and values that differ per segment.
TEST(GridPainterTest, LinesEqualOpenCvsDrawingOfEverySegmentCellForCell) {
  GridSpec grid;
  grid.size_x = 60;
  grid.size_y = 50;
  grid.resolution = 0.5;
  grid.origin_x = -10.0;
  grid.origin_y = -12.5;
  const Pose2 ego{3.0, -2.0, 0.7};
  GridPainter painter(grid, ego, 3);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coordinate(-60.0, 60.0);
  std::uniform_real_distribution<double> step(-6.0, 6.0);
  std::uniform_int_distribution<int> length(2, 60);
  std::uniform_real_distribution<double> thickness(0.3, 4.5);
  int painted = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Vec2> line(length(rng));
    line[0] = Vec2(coordinate(rng), coordinate(rng));
    for (size_t k = 1; k < line.size(); ++k) line[k] = line[k - 1] + Vec2(step(rng), step(rng));
    const double width = thickness(rng);
    const int pixels = std::max(1, static_cast<int>(std::lround(width / grid.resolution)));
    std::vector<cv::Point> fixed;
    for (const Vec2& p : line) fixed.push_back(painter.ToFixed(p));
    cv::Mat expected(grid.size_y, grid.size_x, CV_32F, cv::Scalar(0.0));
    cv::Mat actual = expected.clone();
    const cv::Point* pts = fixed.data();
    const int n = static_cast<int>(fixed.size());
    cv::polylines(expected, &pts, &n, 1, false, cv::Scalar(1.0), pixels, cv::LINE_8, 3);
    painter.DrawPolyline(actual, line, 1.0, width);
    ASSERT_EQ(cv::countNonZero(expected != actual), 0) << "polyline, trial " << trial;
    painted += cv::countNonZero(expected);
    expected.setTo(0.0);
    actual.setTo(0.0);
    for (size_t k = 0; k + 1 < line.size(); ++k) {
      cv::line(expected, fixed[k], fixed[k + 1], cv::Scalar(k + 1.0), pixels, cv::LINE_8, 3);
      painter.DrawSegment(actual, line[k], line[k + 1], k + 1.0, width);
    }
    ASSERT_EQ(cv::countNonZero(expected != actual), 0) << "segments, trial " << trial;
  }
  EXPECT_GT(painted, 5000);  // the lines crossed the grid
}

}  // namespace
}  // namespace g2dp
