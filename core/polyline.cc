// Polylines parameterised by arc length (see geometry.h).
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/geometry.h"

namespace g2dp {

Polyline::Polyline(std::vector<Vec2> points) : points_(std::move(points)) {
  const auto same = [](const Vec2& a, const Vec2& b) { return (a - b).norm() <= 1e-12; };
  points_.erase(std::unique(points_.begin(), points_.end(), same), points_.end());
  arc_lengths_.reserve(points_.size());
  double s = 0.0;
  for (size_t i = 0; i < points_.size(); ++i) {
    if (i > 0) s += (points_[i] - points_[i - 1]).norm();
    arc_lengths_.push_back(s);
  }
}

int Polyline::SegmentAt(double s) const {
  const int last_segment = static_cast<int>(points_.size()) - 2;
  if (last_segment <= 0) return 0;
  // First vertex with arc length > s, minus one: segment i holds s in [s_i, s_{i+1}).
  const auto it = std::upper_bound(arc_lengths_.begin(), arc_lengths_.end(), s);
  const int i = static_cast<int>(it - arc_lengths_.begin()) - 1;
  return std::clamp(i, 0, last_segment);
}

PolylineProjection Polyline::Project(const Vec2& point) const {
  PolylineProjection best;
  if (points_.empty()) return best;
  if (points_.size() == 1) {
    best.lateral_offset = (point - points_[0]).norm();
    return best;
  }
  double best_d2 = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < points_.size(); ++i) {
    const Vec2 ab = points_[i + 1] - points_[i];
    const double len = arc_lengths_[i + 1] - arc_lengths_[i];
    const double t = std::clamp((point - points_[i]).dot(ab) / (len * len), 0.0, 1.0);
    const Vec2 closest = points_[i] + t * ab;
    const double d2 = (point - closest).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      const Vec2 dir = ab / len;
      const Vec2 rel = point - closest;
      const double side = dir.x() * rel.y() - dir.y() * rel.x();
      best.arc_length = arc_lengths_[i] + t * len;
      best.lateral_offset = side >= 0.0 ? std::sqrt(d2) : -std::sqrt(d2);
      best.heading = std::atan2(dir.y(), dir.x());
      best.segment = static_cast<int>(i);
    }
  }
  return best;
}

Vec2 Polyline::PointAt(double s) const {
  if (points_.empty()) return Vec2::Zero();
  if (points_.size() == 1) return points_[0];
  s = std::clamp(s, 0.0, length());
  const int i = SegmentAt(s);
  const double len = arc_lengths_[i + 1] - arc_lengths_[i];
  const double t = std::clamp((s - arc_lengths_[i]) / len, 0.0, 1.0);
  return points_[i] + t * (points_[i + 1] - points_[i]);
}

double Polyline::HeadingAt(double s) const {
  if (points_.size() < 2) return 0.0;
  const int i = SegmentAt(std::clamp(s, 0.0, length()));
  const Vec2 d = points_[i + 1] - points_[i];
  return std::atan2(d.y(), d.x());
}

Pose2 Polyline::PoseAt(double s) const {
  const Vec2 p = PointAt(s);
  return {p.x(), p.y(), HeadingAt(s)};
}

std::vector<Vec2> Polyline::Resample(int count) const {
  std::vector<Vec2> out;
  if (count <= 0 || points_.empty()) return out;
  out.reserve(count);
  if (count == 1) {
    out.push_back(points_.front());
    return out;
  }
  for (int k = 0; k < count; ++k) out.push_back(PointAt(length() * k / (count - 1)));
  return out;
}

Polyline Polyline::Slice(double s0, double s1) const {
  s0 = std::clamp(s0, 0.0, length());
  s1 = std::clamp(s1, 0.0, length());
  if (points_.size() < 2 || s1 <= s0) return Polyline({PointAt(s0)});
  std::vector<Vec2> pts;
  pts.push_back(PointAt(s0));
  for (size_t i = 0; i < points_.size(); ++i) {
    if (arc_lengths_[i] > s0 && arc_lengths_[i] < s1) pts.push_back(points_[i]);
  }
  pts.push_back(PointAt(s1));
  return Polyline(std::move(pts));
}

double Polyline::CurvatureAt(double s) const {
  const int segments = static_cast<int>(points_.size()) - 1;
  if (segments < 2) return 0.0;
  const int i = SegmentAt(std::clamp(s, 0.0, length()));
  const int j0 = std::max(i - 1, 0);
  const int j1 = std::min(i + 1, segments - 1);
  auto heading = [&](int j) {
    const Vec2 d = points_[j + 1] - points_[j];
    return std::atan2(d.y(), d.x());
  };
  auto mid_s = [&](int j) { return 0.5 * (arc_lengths_[j] + arc_lengths_[j + 1]); };
  const double ds = mid_s(j1) - mid_s(j0);
  if (ds <= 0.0) return 0.0;
  return WrapAngle(heading(j1) - heading(j0)) / ds;
}

}  // namespace g2dp
