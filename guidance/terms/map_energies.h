// Map-based energy terms, usable in guidance and in refiners alike. Both read the context's
// ego-frame map (EgoFrameMap) and sum over the future poses k = 1..N (pose 0 is fixed).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/agent.h"
#include "core/energy.h"
#include "guidance/energy_context.h"

namespace g2dp {

// Squared distance of the ego footprint's corners outside the drivable area:
//   E(x) = sum_k sum_{c = 1..4} dist(q_c(x_k), D)^2,   q_c = (x_k, y_k) + R(theta_k) o_c,
// o_c the corners of the footprint (vehicle box + `inflation` on every side) in the body frame,
// dist(., D) = 0 inside any drivable polygon, else the distance to the nearest polygon. Gradient:
// d dist^2 / d q = 2 (q - q*) with q* the closest boundary point, chained through the rotation.
class DrivableAreaEnergy : public EnergyTerm {
 public:
  struct Options {
    double inflation = 0.0;  // m added on every side of the footprint

    template <typename V>
    void Visit(V& v) {
      v("inflation", inflation, "m added on every side of the ego footprint");
    }
    bool IsValid(std::string* error) const;
  };

  // Throws std::invalid_argument when the context has no map or the options are invalid.
  DrivableAreaEnergy(const EnergyContext& context, const Options& options);
  static ContextNeeds Needs(const Options&) {
    ContextNeeds needs;
    needs.map = true;
    return needs;
  }
  std::string_view name() const override { return "drivable_area"; }
  bool Evaluate(const Trajectory& x, double* value, TrajectoryGradient* grad) const override;

  // Distance from a point to the drivable area and the closest boundary point (the point itself
  // when inside).
  double DistanceOutside(const Vec2& point, Vec2* closest) const;

 private:
  std::vector<IndexedPolygon> drivable_area_;  // map's drivable_area, indexed for Contains
  std::array<Vec2, 4> corners_;                // body frame, from the rear axle
};

// Lateral deviation from the route centreline beyond a dead band:
//   E(x) = sum_k max(l_k - deadband, 0)^2,   l_k = |p_k - proj(p_k)|,
// the distance from the rear axle to the cropped route centreline. Gradient:
// 2 (l - deadband) (p - proj(p)) / l. A context without a route centreline gives E = 0.
class RouteEnergy : public EnergyTerm {
 public:
  struct Options {
    double deadband = 0.0;  // m of free lateral deviation

    template <typename V>
    void Visit(V& v) {
      v("deadband", deadband, "m of lateral deviation from the route centreline not penalised");
    }
    bool IsValid(std::string* error) const;
  };

  RouteEnergy(const EnergyContext& context, const Options& options);
  static ContextNeeds Needs(const Options&) {
    ContextNeeds needs;
    needs.map = true;
    return needs;
  }
  std::string_view name() const override { return "route"; }
  bool Evaluate(const Trajectory& x, double* value, TrajectoryGradient* grad) const override;

 private:
  std::shared_ptr<const EgoFrameMap> map_;
  Options options_;
};

}  // namespace g2dp
