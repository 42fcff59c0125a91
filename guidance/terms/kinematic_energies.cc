// Kinematic energy terms (see kinematic_energies.h).
#include "guidance/terms/kinematic_energies.h"

#include <cmath>
#include <stdexcept>

#include "guidance/energy_registry.h"

namespace g2dp {
namespace {

bool AllFinite(const Trajectory& x) {
  for (const Pose2& p : x.poses) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.heading)) return false;
  }
  return std::isfinite(x.dt) && x.dt > 0.0;
}

}  // namespace

bool SpeedLimitEnergy::Options::IsValid(std::string* error) const {
  if (!(limit >= 0.0) || !(margin >= 0.0)) {
    *error = "limit and margin must be >= 0";
    return false;
  }
  return true;
}

SpeedLimitEnergy::SpeedLimitEnergy(const EnergyContext& context, const Options& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("speed_limit energy: " + error);
  const double base = options.limit > 0.0 ? options.limit : context.speed_limit;
  limit_ = base > 0.0 ? base + options.margin : 0.0;
}

bool SpeedLimitEnergy::Evaluate(const Trajectory& x, double* value,
                                TrajectoryGradient* grad) const {
  if (!AllFinite(x)) return false;
  if (grad) grad->setZero(x.size(), 3);
  double total = 0.0;
  const int n = x.size();
  for (int k = 1; k < n && limit_ > 0.0; ++k) {
    const int next = k + 1 < n ? k + 1 : k;
    const int prev = k - 1;
    const double span = (next - prev) * x.dt;
    const Vec2 delta = x.poses[next].position() - x.poses[prev].position();
    const double c = std::cos(x.poses[k].heading), s = std::sin(x.poses[k].heading);
    const double v = (delta.x() * c + delta.y() * s) / span;
    const double excess = v - limit_;
    if (excess <= 0.0) continue;
    total += excess * excess;
    if (grad) {
      const double g = 2.0 * excess / span;
      (*grad)(next, 0) += g * c;
      (*grad)(next, 1) += g * s;
      (*grad)(prev, 0) -= g * c;
      (*grad)(prev, 1) -= g * s;
      (*grad)(k, 2) += g * (-delta.x() * s + delta.y() * c);
    }
  }
  *value = total;
  return std::isfinite(total);
}

bool ComfortEnergy::Options::IsValid(std::string* error) const {
  if (!(acceleration_weight >= 0.0) || !(jerk_weight >= 0.0)) {
    *error = "acceleration_weight and jerk_weight must be >= 0";
    return false;
  }
  return true;
}

ComfortEnergy::ComfortEnergy(const Options& options) : options_(options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("comfort energy: " + error);
}

bool ComfortEnergy::Evaluate(const Trajectory& x, double* value, TrajectoryGradient* grad) const {
  if (!AllFinite(x)) return false;
  if (grad) grad->setZero(x.size(), 3);
  const int n = x.size();
  const double dt = x.dt;
  auto p = [&x](int k) { return x.poses[k].position(); };
  double total = 0.0;
  // Acceleration: stencil (1, -2, 1) / dt^2 on poses k-1, k, k+1.
  const double wa = options_.acceleration_weight * dt, inv_dt2 = 1.0 / (dt * dt);
  for (int k = 1; k + 1 < n; ++k) {
    const Vec2 a = (p(k + 1) - 2.0 * p(k) + p(k - 1)) * inv_dt2;
    total += wa * a.squaredNorm();
    if (grad) {
      const Vec2 g = 2.0 * wa * inv_dt2 * a;
      grad->row(k - 1).head<2>() += g.transpose();
      grad->row(k).head<2>() -= 2.0 * g.transpose();
      grad->row(k + 1).head<2>() += g.transpose();
    }
  }
  // Jerk: stencil (-1, 3, -3, 1) / dt^3 on poses k-1 .. k+2.
  const double wj = options_.jerk_weight * dt, inv_dt3 = inv_dt2 / dt;
  constexpr double kStencil[4] = {-1.0, 3.0, -3.0, 1.0};
  for (int k = 1; k + 2 < n; ++k) {
    const Vec2 j = (p(k + 2) - 3.0 * p(k + 1) + 3.0 * p(k) - p(k - 1)) * inv_dt3;
    total += wj * j.squaredNorm();
    if (grad) {
      const Vec2 g = 2.0 * wj * inv_dt3 * j;
      for (int m = 0; m < 4; ++m) grad->row(k - 1 + m).head<2>() += kStencil[m] * g.transpose();
    }
  }
  *value = total;
  return std::isfinite(total);
}

G2DP_ENERGY_TERM_FILE(kinematic_energies) {
  RegisterEnergyTerm<SpeedLimitEnergy>(registry, "speed_limit",
                                       "squared hinge on speed over the limit");
  RegisterEnergyTerm<ComfortEnergy>(registry, "comfort",
                                    "integrated squared acceleration and jerk");
}

}  // namespace g2dp
