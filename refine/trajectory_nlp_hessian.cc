// The analytic Lagrangian Hessian of the trajectory NLP (see trajectory_nlp.h). Every term emits
// its lower-triangle entries in a fixed order; SetupHessianStructure records that order once and
// maps each emission to a slot, so evaluation is a linear pass with no lookups.
//
// Dynamics of interval k over q = (theta, v, a, kappa), with d = dt (v + dt a / 2),
// phi = theta + kappa d / 2, D = grad d = (0, dt, dt^2/2, 0), P = grad phi =
// (1, kappa dt/2, kappa dt^2/4, d/2), d2phi = dt/2 at (kappa, v) and dt^2/4 at (kappa, a):
//   d2(d cos phi) = -sin(phi) (D P' + P D') + d (-cos(phi) P P' - sin(phi) d2phi)
//   d2(d sin phi) =  cos(phi) (D P' + P D') + d (-sin(phi) P P' + cos(phi) d2phi)
//   d2(kappa d)   = dt at (kappa, v), dt^2/2 at (kappa, a);
// the rows are s_{k+1} - f, so they contribute -lambda d2f.
#include <cmath>
#include <map>
#include <utility>

#include "refine/trajectory_nlp.h"

namespace g2dp {

template <typename Add>
void TrajectoryNlp::VisitHessian(const double* x, double sigma, const double* lambda,
                                 Add&& add) const {
  const NlpLayout& l = layout_;
  const TrajectoryNlpOptions& o = options_;
  const double dt = dt_;
  // Tracking.
  for (int k = 1; k < l.num_poses; ++k) {
    add(l.X(k), l.X(k), sigma * 2.0 * o.position_weight);
    add(l.Y(k), l.Y(k), sigma * 2.0 * o.position_weight);
    add(l.Theta(k), l.Theta(k), sigma * 2.0 * o.heading_weight);
    add(l.V(k), l.V(k), sigma * 2.0 * o.speed_weight);
  }
  const double wj = sigma * 2.0 * o.jerk_weight / (dt * dt);
  const double wk = sigma * 2.0 * o.curvature_rate_weight / (dt * dt);
  for (int k = 0; k < l.intervals(); ++k) {
    // Acceleration, jerk and curvature rate.
    add(l.A(k), l.A(k), sigma * 2.0 * o.accel_weight + wj);
    add(l.Kappa(k), l.Kappa(k), wk);
    if (k > 0) {
      add(l.A(k - 1), l.A(k - 1), wj);
      add(l.A(k), l.A(k - 1), -wj);
      add(l.Kappa(k - 1), l.Kappa(k - 1), wk);
      add(l.Kappa(k), l.Kappa(k - 1), -wk);
    }
    // Yaw acceleration e = (v_k kappa_k - v_{k-1} kappa_{k-1}) / dt: 2 w (grad e grad e' + e d2e).
    const double v = x[l.V(k)], kappa = x[l.Kappa(k)];
    const double vp = k > 0 ? x[l.V(k - 1)] : 0.0, kp = k > 0 ? x[l.Kappa(k - 1)] : 0.0;
    const double omega_prev = k > 0 ? vp * kp : scene_.speed * scene_.curvature;
    const double e = (v * kappa - omega_prev) / dt;
    const double wy = sigma * 2.0 * o.yaw_accel_weight;
    const int idx[4] = {l.V(k), l.Kappa(k), k > 0 ? l.V(k - 1) : -1, k > 0 ? l.Kappa(k - 1) : -1};
    const double ge[4] = {kappa / dt, v / dt, -kp / dt, -vp / dt};
    const int count = k > 0 ? 4 : 2;
    for (int i = 0; i < count; ++i) {
      for (int j = 0; j < count; ++j) {
        if (idx[i] < idx[j]) continue;
        double value = wy * ge[i] * ge[j];
        if (i == 1 && j == 0) value += wy * e / dt;  // d2(v kappa)/dv dkappa = 1
        if (i == 3 && j == 2) value -= wy * e / dt;
        add(idx[i], idx[j], value);
      }
    }
    // Lateral acceleration v^2 kappa.
    const double lam_lat = lambda[l.lateral_accel_offset + k];
    add(l.V(k), l.V(k), lam_lat * 2.0 * kappa);
    add(l.Kappa(k), l.V(k), lam_lat * 2.0 * v);
    // Dynamics.
    const double theta = x[l.Theta(k)], a = x[l.A(k)];
    const double d = dt * (v + 0.5 * dt * a);
    const double phi = theta + 0.5 * kappa * d;
    const double c = std::cos(phi), s = std::sin(phi);
    const double D[4] = {0.0, dt, 0.5 * dt * dt, 0.0};
    const double P[4] = {1.0, 0.5 * kappa * dt, 0.25 * kappa * dt * dt, 0.5 * d};
    const double* lam = &lambda[l.dynamics_offset + 4 * k];
    const int q[4] = {l.Theta(k), l.V(k), l.A(k), l.Kappa(k)};
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j <= i; ++j) {  // q is increasing in index except kappa > a > v > theta
        const double dp = D[i] * P[j] + P[i] * D[j];
        double phi2 = 0.0, kd2 = 0.0;
        if (i == 3 && j == 1) phi2 = 0.5 * dt, kd2 = dt;
        if (i == 3 && j == 2) phi2 = 0.25 * dt * dt, kd2 = 0.5 * dt * dt;
        const double hx = -s * dp + d * (-c * P[i] * P[j] - s * phi2);
        const double hy = c * dp + d * (-s * P[i] * P[j] + c * phi2);
        add(q[i], q[j], -(lam[0] * hx + lam[1] * hy + lam[2] * kd2));
      }
    }
  }
  // Clearance rows.
  for (int r = 0; r < l.num_clearance; ++r) {
    const ClearanceRow& row = clearance_[r];
    const int p = row.pose;
    const double lam = lambda[l.clearance_offset + r];
    const double th = x[l.Theta(p)], ct = std::cos(th), st = std::sin(th), off = row.ego_offset;
    const double dx = x[l.X(p)] + off * ct - row.obstacle_center.x();
    const double dy = x[l.Y(p)] + off * st - row.obstacle_center.y();
    add(l.X(p), l.X(p), lam * 2.0);
    add(l.Y(p), l.Y(p), lam * 2.0);
    add(l.Theta(p), l.X(p), lam * -2.0 * off * st);
    add(l.Theta(p), l.Y(p), lam * 2.0 * off * ct);
    add(l.Theta(p), l.Theta(p), lam * 2.0 * off * (off - dx * ct - dy * st));
  }
}

void TrajectoryNlp::SetupHessianStructure() {
  std::map<std::pair<int, int>, int> slots;
  const std::vector<double> zeros(std::max(num_constraints(), 1), 0.0);
  VisitHessian(x_init_.data(), 1.0, zeros.data(), [&](int i, int j, double) {
    const std::pair<int, int> key(std::max(i, j), std::min(i, j));
    auto it = slots.find(key);
    if (it == slots.end()) {
      it = slots.emplace(key, static_cast<int>(hess_rows_.size())).first;
      hess_rows_.push_back(key.first);
      hess_cols_.push_back(key.second);
    }
    hess_slot_.push_back(it->second);
  });
}

void TrajectoryNlp::EvaluateHessian(const double* x, double sigma, const double* lambda,
                                    double* values) {
  std::fill(values, values + hessian_nonzeros(), 0.0);
  size_t call = 0;
  VisitHessian(x, sigma, lambda,
               [&](int, int, double value) { values[hess_slot_[call++]] += value; });
}

}  // namespace g2dp
