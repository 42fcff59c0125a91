// Rectangle-union shapes (see shapes.h).
#include "evaluation/shapes.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace g2dp {
namespace {

Aabb BoxBound(const OrientedBox& box) {
  const double ex = 0.5 * (std::abs(std::cos(box.heading)) * box.length +
                           std::abs(std::sin(box.heading)) * box.width);
  const double ey = 0.5 * (std::abs(std::sin(box.heading)) * box.length +
                           std::abs(std::cos(box.heading)) * box.width);
  return {box.center.x() - ex, box.center.y() - ey, box.center.x() + ex, box.center.y() + ey};
}

double AabbGap(const Aabb& a, const Aabb& b) {
  const double dx = std::max({a.min_x - b.max_x, b.min_x - a.max_x, 0.0});
  const double dy = std::max({a.min_y - b.max_y, b.min_y - a.max_y, 0.0});
  return std::hypot(dx, dy);
}

OrientedBox SegmentBox(const Vec2& a, const Vec2& b, double half_width) {
  const Vec2 d = b - a;
  return OrientedBox{0.5 * (a + b), std::atan2(d.y(), d.x()), d.norm(), 2.0 * half_width};
}

}  // namespace

void Shape::Add(const OrientedBox& box) {
  const Aabb b = BoxBound(box);
  if (parts.empty()) {
    bound = b;
  } else {
    bound.min_x = std::min(bound.min_x, b.min_x);
    bound.min_y = std::min(bound.min_y, b.min_y);
    bound.max_x = std::max(bound.max_x, b.max_x);
    bound.max_y = std::max(bound.max_y, b.max_y);
  }
  parts.push_back(box);
}

void AddBufferedPolyline(const std::vector<Vec2>& points, double half_width, Shape* shape,
                         double max_bend) {
  if (points.size() < 2) return;
  size_t run_start = 0;
  double run_heading = 0.0;
  bool have_run = false;
  for (size_t i = 0; i + 1 < points.size(); ++i) {
    const Vec2 d = points[i + 1] - points[i];
    if (d.squaredNorm() < 1e-12) continue;
    const double heading = std::atan2(d.y(), d.x());
    if (!have_run) {
      run_start = i;
      run_heading = heading;
      have_run = true;
      continue;
    }
    if (std::abs(WrapAngle(heading - run_heading)) > max_bend) {
      shape->Add(SegmentBox(points[run_start], points[i], half_width));
      run_start = i;
      run_heading = heading;
    }
  }
  if (have_run) shape->Add(SegmentBox(points[run_start], points.back(), half_width));
}

double BoxDistance(const OrientedBox& a, const OrientedBox& b) {
  if (Intersects(a, b)) return 0.0;
  const std::array<Vec2, 4> ca = a.Corners();
  const std::array<Vec2, 4> cb = b.Corners();
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      best = std::min(best, DistanceToSegment(ca[i], cb[j], cb[(j + 1) % 4]));
      best = std::min(best, DistanceToSegment(cb[i], ca[j], ca[(j + 1) % 4]));
    }
  }
  return best;
}

bool ShapesIntersect(const Shape& a, const Shape& b) {
  if (a.empty() || b.empty() || !a.bound.Overlaps(b.bound, 1e-9)) return false;
  for (const OrientedBox& pa : a.parts) {
    const Aabb ba = BoxBound(pa);
    if (!ba.Overlaps(b.bound, 1e-9)) continue;
    for (const OrientedBox& pb : b.parts) {
      if (ba.Overlaps(BoxBound(pb), 1e-9) && Intersects(pa, pb)) return true;
    }
  }
  return false;
}

double ShapeDistance(const Shape& a, const Shape& b) {
  double best = std::numeric_limits<double>::infinity();
  for (const OrientedBox& pa : a.parts) {
    const Aabb ba = BoxBound(pa);
    for (const OrientedBox& pb : b.parts) {
      if (AabbGap(ba, BoxBound(pb)) >= best) continue;
      best = std::min(best, BoxDistance(pa, pb));
      if (best == 0.0) return 0.0;
    }
  }
  return best;
}

}  // namespace g2dp
