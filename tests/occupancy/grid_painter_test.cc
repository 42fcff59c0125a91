#include "occupancy/grid_painter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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

}  // namespace
}  // namespace g2dp
