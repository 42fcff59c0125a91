#include "occupancy/grid_painter.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace g2dp {

GridPainter::GridPainter(const GridSpec& grid, const Pose2& ego, int shift_bits)
    : grid_(grid),
      ego_(ego),
      shift_bits_(shift_bits),
      scale_(std::ldexp(1.0, shift_bits)),
      cos_(std::cos(ego.heading)),
      sin_(std::sin(ego.heading)) {
  const double half_x = 0.5 * grid.size_x * grid.resolution;
  const double half_y = 0.5 * grid.size_y * grid.resolution;
  grid_center_global_ = ToGlobal(ego, Vec2(grid.origin_x + half_x, grid.origin_y + half_y));
  grid_radius_ = std::hypot(half_x, half_y);
}

cv::Point2d GridPainter::ToPixel(const Vec2& global) const {
  const double dx = global.x() - ego_.x;
  const double dy = global.y() - ego_.y;
  const double lx = cos_ * dx + sin_ * dy;
  const double ly = -sin_ * dx + cos_ * dy;
  return {(lx - grid_.origin_x) / grid_.resolution - 0.5,
          (ly - grid_.origin_y) / grid_.resolution - 0.5};
}

cv::Point GridPainter::ToFixed(const Vec2& global) const {
  const cv::Point2d p = ToPixel(global);
  // Clamp far-away vertices so fixed-point coordinates cannot overflow; clipping is unaffected
  // for the grid sizes GridSpec allows.
  const double limit = 1 << 20;
  return {static_cast<int>(std::lround(std::clamp(p.x, -limit, limit) * scale_)),
          static_cast<int>(std::lround(std::clamp(p.y, -limit, limit) * scale_))};
}

bool GridPainter::MayTouch(const Vec2& center, double radius) const {
  return (center - grid_center_global_).norm() <= grid_radius_ + radius;
}

bool GridPainter::MayTouch(const std::vector<Vec2>& points, double margin) const {
  if (points.empty()) return false;
  Vec2 lo = points[0], hi = points[0];
  for (const Vec2& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec2 c = grid_center_global_;
  const double dx = std::max({lo.x() - c.x(), 0.0, c.x() - hi.x()});
  const double dy = std::max({lo.y() - c.y(), 0.0, c.y() - hi.y()});
  return std::hypot(dx, dy) <= grid_radius_ + margin;
}

void GridPainter::FillPolygon(cv::Mat& image, const Polygon& global, double value) {
  if (global.size() < 3) return;
  pixels_.clear();
  for (const Vec2& p : global) pixels_.push_back(ToPixel(p));
  FillPixelPolygon(image, pixels_, static_cast<float>(value));
}

void GridPainter::FillBox(cv::Mat& image, const OrientedBox& box, double value) {
  pixels_.clear();
  for (const Vec2& p : box.Corners()) pixels_.push_back(ToPixel(p));
  FillPixelPolygon(image, pixels_, static_cast<float>(value));
}

void GridPainter::FillPixelPolygon(cv::Mat& image, const std::vector<cv::Point2d>& polygon,
                                   float value) {
  if (polygon.size() < 3) return;
  double v_min = polygon[0].y, v_max = polygon[0].y;
  for (const cv::Point2d& p : polygon) {
    v_min = std::min(v_min, p.y);
    v_max = std::max(v_max, p.y);
  }
  const int rows = image.rows, cols = image.cols;
  const int j0 = std::max(0, static_cast<int>(std::ceil(v_min)));
  const int j1 = std::min(rows - 1, static_cast<int>(std::ceil(v_max)) - 1);
  if (j0 > j1) return;
  // Each edge with the rows it crosses: an edge counts for rows y with
  // min(a.y, b.y) <= y < max(a.y, b.y) (half-open in v), i.e. ceil(min) .. ceil(max) - 1.
  const size_t n = polygon.size();
  edges_.clear();
  for (size_t k = 0; k < n; ++k) {
    const double ya = polygon[k].y, yb = polygon[(k + 1) % n].y;
    if (ya == yb) continue;
    const double first = std::max(std::ceil(std::min(ya, yb)), static_cast<double>(j0));
    const double last = std::min(std::ceil(std::max(ya, yb)) - 1.0, static_cast<double>(j1));
    if (first <= last) {
      edges_.push_back({static_cast<int>(first), static_cast<int>(last), static_cast<int>(k)});
    }
  }
  std::sort(edges_.begin(), edges_.end(),
            [](const Edge& a, const Edge& b) { return a.first_row < b.first_row; });
  active_.clear();
  size_t next = 0;
  for (int j = j0; j <= j1; ++j) {
    while (next < edges_.size() && edges_[next].first_row == j) active_.push_back(edges_[next++]);
    active_.erase(std::remove_if(active_.begin(), active_.end(),
                                 [j](const Edge& e) { return e.last_row < j; }),
                  active_.end());
    if (active_.empty()) continue;
    const double y = j;
    crossings_.clear();
    for (const Edge& e : active_) {
      const cv::Point2d& a = polygon[e.index];
      const cv::Point2d& b = polygon[(e.index + 1) % n];
      crossings_.push_back(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
    }
    std::sort(crossings_.begin(), crossings_.end());
    float* row = image.ptr<float>(j);
    for (size_t k = 0; k + 1 < crossings_.size(); k += 2) {
      const double lo = std::max(crossings_[k], -1.0);
      const double hi = std::min(crossings_[k + 1], static_cast<double>(cols));
      const int i0 = std::max(0, static_cast<int>(std::ceil(lo)));
      const int i1 = std::min(cols, static_cast<int>(std::ceil(hi)));
      for (int i = i0; i < i1; ++i) row[i] = value;
    }
  }
}

int GridPainter::ThicknessPixels(double thickness_m) const {
  return std::max(1, static_cast<int>(std::lround(thickness_m / grid_.resolution)));
}

bool GridPainter::SegmentMayTouch(const cv::Point& a, const cv::Point& b, int thickness) const {
  // OpenCV's thick line is a band of half-width thickness / 2 with round caps of that radius at
  // both ends (integer centres), so it paints nothing farther than thickness / 2 + 1 pixel from
  // the segment; two more pixels absorb the rounding of the fixed-point coordinates.
  const double reach = (0.5 * thickness + 3.0) * scale_;
  const double lo_x = -reach, hi_x = (grid_.size_x - 1) * scale_ + reach;
  const double lo_y = -reach, hi_y = (grid_.size_y - 1) * scale_ + reach;
  return !(std::max(a.x, b.x) < lo_x || std::min(a.x, b.x) > hi_x || std::max(a.y, b.y) < lo_y ||
           std::min(a.y, b.y) > hi_y);
}

void GridPainter::DrawPolyline(cv::Mat& image, const std::vector<Vec2>& global, double value,
                               double thickness_m) {
  if (global.size() < 2) return;
  points_.clear();
  for (const Vec2& p : global) points_.push_back(ToFixed(p));
  const int thickness = ThicknessPixels(thickness_m);
  // Drawn as the runs of segments that may touch the grid: a run's first point gets the cap the
  // segment before it (left out, painting nothing in the grid) would have drawn there, so the
  // cells are those of the whole polyline.
  const int count = static_cast<int>(points_.size());
  for (int first = 0; first + 1 < count;) {
    if (!SegmentMayTouch(points_[first], points_[first + 1], thickness)) {
      ++first;
      continue;
    }
    int last = first + 1;  // the run's last point
    while (last + 1 < count && SegmentMayTouch(points_[last], points_[last + 1], thickness)) ++last;
    const cv::Point* pts = points_.data() + first;
    const int n = last - first + 1;
    cv::polylines(image, &pts, &n, 1, false, cv::Scalar(value), thickness, cv::LINE_8, shift_bits_);
    first = last;
  }
}

void GridPainter::DrawSegment(cv::Mat& image, const Vec2& a, const Vec2& b, double value,
                              double thickness_m) {
  const cv::Point pa = ToFixed(a), pb = ToFixed(b);
  const int thickness = ThicknessPixels(thickness_m);
  if (!SegmentMayTouch(pa, pb, thickness)) return;  // it would paint no cell
  cv::line(image, pa, pb, cv::Scalar(value), thickness, cv::LINE_8, shift_bits_);
}

}  // namespace g2dp
