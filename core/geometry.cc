// Poses, frame transforms, oriented boxes and polygons (see geometry.h for the maths).
#include "core/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace g2dp {
namespace {

constexpr double kBoundaryEps = 1e-9;

double Cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Orientation of c relative to the directed line a -> b: +1 left, -1 right, 0 collinear.
int Orientation(const Vec2& a, const Vec2& b, const Vec2& c) {
  const double cross = Cross(b - a, c - a);
  const double scale = std::max({1.0, (b - a).squaredNorm(), (c - a).squaredNorm()});
  if (std::abs(cross) <= 1e-12 * scale) return 0;
  return cross > 0.0 ? 1 : -1;
}

// For c collinear with [a, b]: whether c lies within the segment's bounding box.
bool OnSegment(const Vec2& a, const Vec2& b, const Vec2& c) {
  return c.x() <= std::max(a.x(), b.x()) + kBoundaryEps &&
         c.x() >= std::min(a.x(), b.x()) - kBoundaryEps &&
         c.y() <= std::max(a.y(), b.y()) + kBoundaryEps &&
         c.y() >= std::min(a.y(), b.y()) - kBoundaryEps;
}

}  // namespace

Aabb Aabb::Of(const std::vector<Vec2>& points, double margin) {
  Aabb box;
  if (points.empty()) return box;
  box.min_x = box.max_x = points[0].x();
  box.min_y = box.max_y = points[0].y();
  for (const Vec2& p : points) {
    box.min_x = std::min(box.min_x, p.x());
    box.max_x = std::max(box.max_x, p.x());
    box.min_y = std::min(box.min_y, p.y());
    box.max_y = std::max(box.max_y, p.y());
  }
  box.min_x -= margin;
  box.min_y -= margin;
  box.max_x += margin;
  box.max_y += margin;
  return box;
}

Aabb Aabb::Of(const Polygon& polygon) { return Of(polygon, 0.0); }

double Aabb::SquaredDistance(const Vec2& p) const {
  const double dx = std::max({0.0, min_x - p.x(), p.x() - max_x});
  const double dy = std::max({0.0, min_y - p.y(), p.y() - max_y});
  return dx * dx + dy * dy;
}

double WrapAngle(double angle) {
  double wrapped = std::fmod(angle + kPi, 2.0 * kPi);
  if (wrapped <= 0.0) wrapped += 2.0 * kPi;
  return wrapped - kPi;
}

Vec2 ToLocal(const Pose2& frame, const Vec2& global) {
  const double c = std::cos(frame.heading);
  const double s = std::sin(frame.heading);
  const double dx = global.x() - frame.x;
  const double dy = global.y() - frame.y;
  return {c * dx + s * dy, -s * dx + c * dy};
}

Vec2 ToGlobal(const Pose2& frame, const Vec2& local) {
  const double c = std::cos(frame.heading);
  const double s = std::sin(frame.heading);
  return {frame.x + c * local.x() - s * local.y(), frame.y + s * local.x() + c * local.y()};
}

Pose2 ToLocal(const Pose2& frame, const Pose2& global) {
  const Vec2 p = ToLocal(frame, global.position());
  return {p.x(), p.y(), WrapAngle(global.heading - frame.heading)};
}

Pose2 ToGlobal(const Pose2& frame, const Pose2& local) {
  const Vec2 p = ToGlobal(frame, local.position());
  return {p.x(), p.y(), WrapAngle(local.heading + frame.heading)};
}

Pose2 AdvanceAlongHeading(const Pose2& pose, double distance) {
  return {pose.x + distance * std::cos(pose.heading), pose.y + distance * std::sin(pose.heading),
          pose.heading};
}

Vec2 OrientedBox::Forward() const { return {std::cos(heading), std::sin(heading)}; }
Vec2 OrientedBox::Left() const { return {-std::sin(heading), std::cos(heading)}; }

std::array<Vec2, 4> OrientedBox::Corners() const {
  const Vec2 f = 0.5 * length * Forward();
  const Vec2 l = 0.5 * width * Left();
  return {center + f + l, center - f + l, center - f - l, center + f - l};
}

Polygon OrientedBox::AsPolygon() const {
  const std::array<Vec2, 4> corners = Corners();
  return Polygon(corners.begin(), corners.end());
}

double SignedDistance(const OrientedBox& a, const OrientedBox& b) {
  const Vec2 fa = a.Forward(), la = a.Left(), fb = b.Forward(), lb = b.Left();
  const Vec2 delta = b.center - a.center;
  // Half-extent of a box with axes (f, l) projected on the unit axis n.
  auto radius = [](const OrientedBox& box, const Vec2& f, const Vec2& l, const Vec2& n) {
    return 0.5 * box.length * std::abs(f.dot(n)) + 0.5 * box.width * std::abs(l.dot(n));
  };
  double d = -std::numeric_limits<double>::infinity();
  for (const Vec2& n : {fa, la, fb, lb}) {
    const double gap = std::abs(delta.dot(n)) - (radius(a, fa, la, n) + radius(b, fb, lb, n));
    d = std::max(d, gap);
  }
  return d;
}

bool Intersects(const OrientedBox& a, const OrientedBox& b) {
  return SignedDistance(a, b) <= kBoundaryEps;
}

double DistanceToSegment(const Vec2& point, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 <= 0.0) return (point - a).norm();
  const double t = std::clamp((point - a).dot(ab) / len2, 0.0, 1.0);
  return (point - (a + t * ab)).norm();
}

double DistanceToBoundary(const Polygon& polygon, const Vec2& point) {
  const size_t n = polygon.size();
  if (n == 0) return std::numeric_limits<double>::infinity();
  if (n == 1) return (point - polygon[0]).norm();
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < n; ++i) {
    best = std::min(best, DistanceToSegment(point, polygon[i], polygon[(i + 1) % n]));
  }
  return best;
}

namespace {

// One edge [pj, pi] of the even-odd test: true when the point lies on it (within kBoundaryEps);
// otherwise flips *inside when the rightward ray from the point crosses it. An edge whose y-range,
// widened by kBoundaryEps, misses point.y() does neither.
bool OnEdgeOrCross(const Vec2& pi, const Vec2& pj, const Vec2& point, bool* inside) {
  // Boundary test only for edges whose bounding box holds the point (cheap rejection).
  if (point.x() >= std::min(pi.x(), pj.x()) - kBoundaryEps &&
      point.x() <= std::max(pi.x(), pj.x()) + kBoundaryEps &&
      point.y() >= std::min(pi.y(), pj.y()) - kBoundaryEps &&
      point.y() <= std::max(pi.y(), pj.y()) + kBoundaryEps &&
      DistanceToSegment(point, pj, pi) <= kBoundaryEps) {
    return true;
  }
  if ((pi.y() > point.y()) != (pj.y() > point.y())) {
    const double x_cross = pj.x() + (point.y() - pj.y()) * (pi.x() - pj.x()) / (pi.y() - pj.y());
    if (point.x() < x_cross) *inside = !*inside;
  }
  return false;
}

}  // namespace

bool Contains(const Polygon& polygon, const Vec2& point) {
  const size_t n = polygon.size();
  if (n < 3) return n > 0 && DistanceToBoundary(polygon, point) <= kBoundaryEps;
  bool inside = false;
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    if (OnEdgeOrCross(polygon[i], polygon[j], point, &inside)) return true;
  }
  return inside;
}

IndexedPolygon::IndexedPolygon(Polygon polygon)
    : polygon_(std::move(polygon)), bounds_(Aabb::Of(polygon_)) {
  const size_t n = polygon_.size();
  if (n < 3) return;
  const int buckets = static_cast<int>(std::max<size_t>(1, n / 4));
  y0_ = bounds_.min_y - kBoundaryEps;
  const double height = bounds_.max_y + kBoundaryEps - y0_;
  inv_bucket_height_ = height > 0.0 ? buckets / height : 0.0;
  // Edge i runs from vertex i - 1 to vertex i. Two passes: count per bucket, then fill.
  auto range = [&](size_t i, int* first, int* last) {
    const Vec2& a = polygon_[i];
    const Vec2& b = polygon_[(i + n - 1) % n];
    *first = Bucket(std::min(a.y(), b.y()) - kBoundaryEps);
    *last = Bucket(std::max(a.y(), b.y()) + kBoundaryEps);
  };
  start_.assign(buckets + 1, 0);
  for (size_t i = 0; i < n; ++i) {
    int first, last;
    range(i, &first, &last);
    for (int b = first; b <= last; ++b) ++start_[b + 1];
  }
  for (int b = 0; b < buckets; ++b) start_[b + 1] += start_[b];
  edges_.resize(start_.back());
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (size_t i = 0; i < n; ++i) {
    int first, last;
    range(i, &first, &last);
    for (int b = first; b <= last; ++b) edges_[fill[b]++] = static_cast<int>(i);
  }
}

int IndexedPolygon::Bucket(double y) const {
  const int last = static_cast<int>(start_.size()) - 2;
  const double b = std::floor((y - y0_) * inv_bucket_height_);
  if (!(b > 0.0)) return 0;  // below the first bucket, or not a number
  return b >= last ? last : static_cast<int>(b);
}

bool IndexedPolygon::Contains(const Vec2& point) const {
  if (start_.empty()) return g2dp::Contains(polygon_, point);
  if (!bounds_.Contains(point, kBoundaryEps)) return false;
  const size_t n = polygon_.size();
  const int b = Bucket(point.y());
  bool inside = false;
  for (int k = start_[b]; k < start_[b + 1]; ++k) {
    const size_t i = static_cast<size_t>(edges_[k]);
    if (OnEdgeOrCross(polygon_[i], polygon_[(i + n - 1) % n], point, &inside)) return true;
  }
  return inside;
}

double IndexedPolygon::DistanceTo(const Vec2& point) const {
  return Contains(point) ? 0.0 : DistanceToBoundary(polygon_, point);
}

double DistanceToPolygon(const Polygon& polygon, const Vec2& point) {
  if (Contains(polygon, point)) return 0.0;
  return DistanceToBoundary(polygon, point);
}

bool SegmentsIntersect(const Vec2& a0, const Vec2& a1, const Vec2& b0, const Vec2& b1) {
  const int o1 = Orientation(a0, a1, b0);
  const int o2 = Orientation(a0, a1, b1);
  const int o3 = Orientation(b0, b1, a0);
  const int o4 = Orientation(b0, b1, a1);
  if (o1 != o2 && o3 != o4) return true;  // proper crossing, or an endpoint on the other
  if (o1 == 0 && OnSegment(a0, a1, b0)) return true;
  if (o2 == 0 && OnSegment(a0, a1, b1)) return true;
  if (o3 == 0 && OnSegment(b0, b1, a0)) return true;
  if (o4 == 0 && OnSegment(b0, b1, a1)) return true;
  return false;
}

bool PolygonsIntersect(const Polygon& a, const Polygon& b) {
  if (a.empty() || b.empty()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    const Vec2& a0 = a[i];
    const Vec2& a1 = a[(i + 1) % a.size()];
    for (size_t j = 0; j < b.size(); ++j) {
      if (SegmentsIntersect(a0, a1, b[j], b[(j + 1) % b.size()])) return true;
    }
  }
  return Contains(a, b[0]) || Contains(b, a[0]);
}

double SignedArea(const Polygon& polygon) {
  double twice_area = 0.0;
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) twice_area += Cross(polygon[i], polygon[(i + 1) % n]);
  return 0.5 * twice_area;
}

}  // namespace g2dp
