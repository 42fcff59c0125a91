// Map-based energy terms (see map_energies.h).
#include "guidance/terms/map_energies.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "guidance/energy_registry.h"

namespace g2dp {
namespace {

bool FinitePose(const Pose2& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.heading);
}

// Closest point to `p` on segment [a, b].
Vec2 ClosestOnSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 <= 0.0) return a;
  const double s = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return a + s * ab;
}

}  // namespace

bool DrivableAreaEnergy::Options::IsValid(std::string* error) const {
  if (!(inflation >= 0.0)) {
    *error = "inflation must be >= 0";
    return false;
  }
  return true;
}

DrivableAreaEnergy::DrivableAreaEnergy(const EnergyContext& context, const Options& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("drivable_area energy: " + error);
  if (!context.map) throw std::invalid_argument("drivable_area energy: the context has no map");
  const double half_length = context.vehicle.length() / 2.0 + options.inflation;
  const double half_width = context.vehicle.width / 2.0 + options.inflation;
  const double center = context.vehicle.rear_axle_to_center();
  drivable_area_.reserve(context.map->drivable_area.size());
  for (const Polygon& polygon : context.map->drivable_area) drivable_area_.emplace_back(polygon);
  corners_ = {Vec2(center + half_length, half_width), Vec2(center - half_length, half_width),
              Vec2(center - half_length, -half_width), Vec2(center + half_length, -half_width)};
}

double DrivableAreaEnergy::DistanceOutside(const Vec2& point, Vec2* closest) const {
  for (const IndexedPolygon& area : drivable_area_) {
    if (area.Contains(point)) {
      *closest = point;
      return 0.0;
    }
  }
  double best = std::numeric_limits<double>::infinity();
  *closest = point;
  for (const IndexedPolygon& area : drivable_area_) {
    if (area.bounds().SquaredDistance(point) >= best) continue;  // no edge of it can be closer
    const Polygon& polygon = area.polygon();
    const size_t n = polygon.size();
    for (size_t i = 0; i < n; ++i) {
      const Vec2 q = ClosestOnSegment(point, polygon[i], polygon[(i + 1) % n]);
      const double d = (point - q).squaredNorm();
      if (d < best) {
        best = d;
        *closest = q;
      }
    }
  }
  return std::isfinite(best) ? std::sqrt(best) : 0.0;
}

bool DrivableAreaEnergy::Evaluate(const Trajectory& x, double* value,
                                  TrajectoryGradient* grad) const {
  if (grad) grad->setZero(x.size(), 3);
  double total = 0.0;
  for (int k = 1; k < x.size(); ++k) {
    const Pose2& pose = x.poses[k];
    if (!FinitePose(pose)) return false;
    const double c = std::cos(pose.heading), s = std::sin(pose.heading);
    for (const Vec2& o : corners_) {
      const Vec2 r(c * o.x() - s * o.y(), s * o.x() + c * o.y());  // R(theta) o
      const Vec2 q = pose.position() + r;
      Vec2 closest;
      const double d = DistanceOutside(q, &closest);
      if (d <= 0.0) continue;
      total += d * d;
      if (grad) {
        const Vec2 g = 2.0 * (q - closest);
        (*grad)(k, 0) += g.x();
        (*grad)(k, 1) += g.y();
        (*grad)(k, 2) += g.dot(Vec2(-r.y(), r.x()));  // d q / d theta = R'(theta) o
      }
    }
  }
  *value = total;
  return std::isfinite(total);
}

bool RouteEnergy::Options::IsValid(std::string* error) const {
  if (!(deadband >= 0.0)) {
    *error = "deadband must be >= 0";
    return false;
  }
  return true;
}

RouteEnergy::RouteEnergy(const EnergyContext& context, const Options& options)
    : map_(context.map), options_(options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("route energy: " + error);
  if (!map_) throw std::invalid_argument("route energy: the context has no map");
}

bool RouteEnergy::Evaluate(const Trajectory& x, double* value, TrajectoryGradient* grad) const {
  if (grad) grad->setZero(x.size(), 3);
  const Polyline& route = map_->route_centerline;
  double total = 0.0;
  for (int k = 1; k < x.size(); ++k) {
    const Pose2& pose = x.poses[k];
    if (!FinitePose(pose)) return false;
    if (route.empty()) continue;
    const Vec2 p = pose.position();
    const Vec2 offset = p - route.PointAt(route.Project(p).arc_length);
    const double l = offset.norm();
    const double excess = l - options_.deadband;
    if (excess <= 0.0) continue;
    total += excess * excess;
    if (grad) grad->row(k).head<2>() = (2.0 * excess / l) * offset.transpose();
  }
  *value = total;
  return std::isfinite(total);
}

G2DP_ENERGY_TERM_FILE(map_energies) {
  RegisterEnergyTerm<DrivableAreaEnergy>(
      registry, "drivable_area", "squared distance of footprint corners outside the drivable area");
  RegisterEnergyTerm<RouteEnergy>(registry, "route",
                                  "squared lateral distance to the route centreline");
}

}  // namespace g2dp
