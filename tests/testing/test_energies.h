// Energy terms for tests of the energy layer, the guidance hook and the refiners (header-only, so
// any test executable can use them): a per-waypoint template and a quadratic tracking term.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/energy.h"

namespace g2dp::testing {

inline bool AllFinite(const Trajectory& x) {
  for (const Pose2& p : x.poses) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.heading)) return false;
  }
  return true;
}

// E(x) = sum_k e_k(x_k), so a test term only writes its per-waypoint maths.
class WaypointEnergy : public EnergyTerm {
 public:
  bool Evaluate(const Trajectory& x, double* value, TrajectoryGradient* grad) const final {
    if (!AllFinite(x)) return false;
    if (grad) grad->resize(x.size(), 3);
    double sum = 0.0;
    for (int k = 0; k < x.size(); ++k) {
      sum += ValueAtWaypoint(k, x.poses[k], grad ? grad->row(k).data() : nullptr);
    }
    *value = sum;
    return std::isfinite(sum) && (!grad || grad->allFinite());
  }

 protected:
  // e_k at pose k and, when grad != nullptr, d e_k / d(x, y, heading) into grad[0..2].
  virtual double ValueAtWaypoint(int k, const Pose2& pose, double* grad) const = 0;
};

// E(x) = sum_k w_k (|p_k - r_k|^2 + wrap(theta_k - theta_ref_k)^2). Empty `weights` means all 1;
// otherwise one weight per reference pose (std::invalid_argument if not). Evaluate returns false
// when x and the reference differ in size.
class QuadraticEnergy : public EnergyTerm {
 public:
  QuadraticEnergy(Trajectory reference, std::vector<double> weights)
      : reference_(std::move(reference)), weights_(std::move(weights)) {
    if (weights_.empty()) weights_.assign(reference_.poses.size(), 1.0);
    if (weights_.size() != reference_.poses.size()) {
      throw std::invalid_argument("QuadraticEnergy: " + std::to_string(weights_.size()) +
                                  " weights for " + std::to_string(reference_.poses.size()) +
                                  " reference poses");
    }
  }
  std::string_view name() const override { return "quadratic"; }
  bool Evaluate(const Trajectory& x, double* value, TrajectoryGradient* grad) const override {
    if (x.size() != reference_.size() || !AllFinite(x)) return false;
    if (grad) grad->resize(x.size(), 3);
    double sum = 0.0;
    for (int k = 0; k < x.size(); ++k) {
      const Pose2& p = x.poses[k];
      const Pose2& r = reference_.poses[k];
      const double dx = p.x - r.x, dy = p.y - r.y, dh = WrapAngle(p.heading - r.heading);
      const double w = weights_[k];
      sum += w * (dx * dx + dy * dy + dh * dh);
      if (grad) grad->row(k) << 2.0 * w * dx, 2.0 * w * dy, 2.0 * w * dh;
    }
    *value = sum;
    return std::isfinite(sum);
  }

 private:
  Trajectory reference_;
  std::vector<double> weights_;
};

}  // namespace g2dp::testing
