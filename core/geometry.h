// Planar geometry shared by every layer: poses, frame transforms, oriented boxes with a
// separating-axis signed distance, polygons, and polylines with arc-length projection.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

namespace g2dp {

using Vec2 = Eigen::Vector2d;
using Polygon = std::vector<Vec2>;  // simple polygon, vertices in order, not closed

constexpr double kPi = 3.14159265358979323846;

// A planar pose: position (m) and heading (rad, counter-clockwise from +x).
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double heading = 0.0;
  Vec2 position() const { return {x, y}; }
};

// Wraps an angle into (-pi, pi].
double WrapAngle(double angle);

// Frame transforms. `frame` is the pose of the local frame in the global frame:
// p_local = R(-theta) (p_global - t),  p_global = R(theta) p_local + t.
Vec2 ToLocal(const Pose2& frame, const Vec2& global);
Vec2 ToGlobal(const Pose2& frame, const Vec2& local);
Pose2 ToLocal(const Pose2& frame, const Pose2& global);
Pose2 ToGlobal(const Pose2& frame, const Pose2& local);

// Moves a pose `distance` metres along its own heading (e.g. rear axle -> box centre).
Pose2 AdvanceAlongHeading(const Pose2& pose, double distance);

// Axis-aligned bounding box.
struct Aabb {
  double min_x = 0.0, min_y = 0.0, max_x = 0.0, max_y = 0.0;
  bool Contains(const Vec2& p, double margin = 0.0) const {
    return p.x() >= min_x - margin && p.x() <= max_x + margin && p.y() >= min_y - margin &&
           p.y() <= max_y + margin;
  }
  bool Overlaps(const Aabb& o, double margin = 0.0) const {
    return min_x <= o.max_x + margin && o.min_x <= max_x + margin && min_y <= o.max_y + margin &&
           o.min_y <= max_y + margin;
  }
  // Squared distance from p to the box (0 inside or on it).
  double SquaredDistance(const Vec2& p) const;
  static Aabb Of(const Polygon& polygon);
  static Aabb Of(const std::vector<Vec2>& points, double margin);
};

// A rectangle of `length` along `heading` and `width` across it, centred at `center`.
struct OrientedBox {
  Vec2 center = Vec2::Zero();
  double heading = 0.0;
  double length = 0.0;
  double width = 0.0;

  // Corners in nuPlan's order: front-left, rear-left, rear-right, front-right.
  std::array<Vec2, 4> Corners() const;
  Polygon AsPolygon() const;
  // Unit vectors along the length (forward) and across it (left).
  Vec2 Forward() const;
  Vec2 Left() const;
};

// Separating-axis signed distance between two rectangles:
//   d = max over the four edge normals n of  gap(n),
//   gap(n) = |(c_b - c_a) . n| - (r_a(n) + r_b(n)),  r(n) = half-extent of a box projected on n.
// d > 0: separated, and d is a lower bound of their Euclidean distance (exact when the closest
// features are an edge and a face); d <= 0: overlapping (touching at 0), -d is the smallest
// penetration along the four axes. This is Diffusion Planner's batch_signed_distance_rect.
double SignedDistance(const OrientedBox& a, const OrientedBox& b);

// True when the rectangles overlap or touch.
bool Intersects(const OrientedBox& a, const OrientedBox& b);

// Point in polygon (even-odd rule; points on the boundary count as inside).
bool Contains(const Polygon& polygon, const Vec2& point);

// A polygon with its edges bucketed by y (about four vertices per bucket, each edge in every
// bucket its y-range widened by the boundary tolerance meets). Contains(p) runs the even-odd test
// of Contains(polygon, p) over the edges of p.y's bucket only: every edge that can cross the ray
// from p or hold p lies there, so the answer is the same, in O(n / buckets) instead of O(n).
class IndexedPolygon {
 public:
  explicit IndexedPolygon(Polygon polygon);
  const Polygon& polygon() const { return polygon_; }
  const Aabb& bounds() const { return bounds_; }
  bool Contains(const Vec2& point) const;
  // DistanceToPolygon(polygon(), p): 0 inside or on the boundary, else the boundary's distance.
  double DistanceTo(const Vec2& point) const;

 private:
  int Bucket(double y) const;  // floor((y - y0) / height), clamped to the buckets

  Polygon polygon_;
  Aabb bounds_;
  double y0_ = 0.0;
  double inv_bucket_height_ = 0.0;
  std::vector<int> start_;  // bucket b's edges are edges_[start_[b], start_[b + 1])
  std::vector<int> edges_;  // edge i runs from vertex i - 1 to vertex i
};

// Euclidean distance from a point to a segment.
double DistanceToSegment(const Vec2& point, const Vec2& a, const Vec2& b);
// Distance from a point to the polygon's region (0 inside or on the boundary).
double DistanceToPolygon(const Polygon& polygon, const Vec2& point);
// Distance from a point to the polygon's boundary (also when inside).
double DistanceToBoundary(const Polygon& polygon, const Vec2& point);
// True when segments [a0, a1] and [b0, b1] intersect or touch.
bool SegmentsIntersect(const Vec2& a0, const Vec2& a1, const Vec2& b0, const Vec2& b1);
// True when the two polygons' regions overlap or touch.
bool PolygonsIntersect(const Polygon& a, const Polygon& b);
// Signed area (positive for counter-clockwise vertex order).
double SignedArea(const Polygon& polygon);

// Where a point projects onto a polyline.
struct PolylineProjection {
  double arc_length = 0.0;      // s of the closest point, in [0, length]
  double lateral_offset = 0.0;  // signed distance, positive to the left of the direction of travel
  double heading = 0.0;         // heading of the segment at the closest point
  int segment = 0;              // index i of the closest segment [p_i, p_{i+1}]
};

// An open polyline parameterised by arc length s in [0, length()].
class Polyline {
 public:
  Polyline() = default;
  explicit Polyline(std::vector<Vec2> points);  // consecutive duplicates are dropped

  const std::vector<Vec2>& points() const { return points_; }
  const std::vector<double>& arc_lengths() const { return arc_lengths_; }
  double length() const { return arc_lengths_.empty() ? 0.0 : arc_lengths_.back(); }
  bool empty() const { return points_.size() < 2; }

  // Closest point on the polyline (global search over all segments).
  PolylineProjection Project(const Vec2& point) const;
  // Point and heading at arc length s (clamped to [0, length]).
  Vec2 PointAt(double s) const;
  double HeadingAt(double s) const;
  Pose2 PoseAt(double s) const;
  // Polyline resampled at `count` points evenly spaced in arc length.
  std::vector<Vec2> Resample(int count) const;
  // The piece between arc lengths s0 < s1 (clamped).
  Polyline Slice(double s0, double s1) const;
  // Curvature (1/m) at arc length s, from the heading change across neighbouring segments.
  double CurvatureAt(double s) const;

 private:
  int SegmentAt(double s) const;
  std::vector<Vec2> points_;
  std::vector<double> arc_lengths_;
};

}  // namespace g2dp
