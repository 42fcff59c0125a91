// `constant_velocity`: every observed agent's current box propagated at constant speed and yaw
// rate (CTRV), blurred by a position uncertainty that grows with the horizon.
//
// Agent a at time t = tau * slice_dt: speed v and course phi from its current velocity, yaw rate
// omega = wrap(theta_now - theta_{now - yaw_rate_window}) / yaw_rate_window clamped to
// +-max_yaw_rate (0 for static objects or v < min_speed), centre
//   c(t) = c0 + v t (cos phi, sin phi)                                  if |omega| < 1e-3,
//   c(t) = c0 + (v / omega) (sin(phi + omega t) - sin phi, cos phi - cos(phi + omega t)) otherwise,
// heading theta(t) = theta_now + omega t. Its footprint (half-length l, half-width w) with a
// Gaussian position error of standard deviations
//   sigma_lon(t) = sigma0 + (growth_lon + growth_speed v) t,  sigma_lat(t) = sigma0 + growth_lat t
// along / across the heading (sigma0 alone for static objects, which do not move) covers a point
// with box-frame offset (p, q) with probability
//   p_a = [Phi((l - p) / sigma_lon) + Phi((l + p) / sigma_lon) - 1]
//       * [Phi((w - q) / sigma_lat) + Phi((w + q) / sigma_lat) - 1]
// (the box indicator convolved with the Gaussian; Phi the standard normal CDF, tabulated). The
// agents combine as independent events: O_tau = 1 - prod_a (1 - p_a), in [0, 1]. Each p_a is
// evaluated only within 3.5 sigma of its box.
#pragma once

#include <vector>

#include "occupancy/occupancy_predictor.h"

namespace g2dp {

struct ConstantVelocityOptions {
  OccupancyGridOptions grid;
  double sigma0 = 0.25;          // m, position uncertainty now
  double growth_lon = 0.2;       // m/s
  double growth_lat = 0.15;      // m/s
  double growth_speed = 0.05;    // (m/s) per (m/s) of speed, along the heading
  double max_yaw_rate = 0.6;     // rad/s
  double yaw_rate_window = 0.5;  // s of history for the yaw-rate estimate
  double history_dt = 0.1;       // s between ObservedAgent history states
  double min_speed = 0.3;        // m/s below which an agent is treated as standing still
  bool include_static = true;

  template <typename V>
  void Visit(V& v) {
    v("grid", grid, "grid and time axis");
    v("sigma0", sigma0, "position standard deviation (m) at t = 0");
    v("growth_lon", growth_lon, "growth (m/s) of the along-heading standard deviation");
    v("growth_lat", growth_lat, "growth (m/s) of the across-heading standard deviation");
    v("growth_speed", growth_speed, "extra along-heading growth per m/s of speed");
    v("max_yaw_rate", max_yaw_rate, "clamp (rad/s) of the estimated yaw rate");
    v("yaw_rate_window", yaw_rate_window, "history (s) over which the yaw rate is estimated");
    v("history_dt", history_dt, "seconds between observed history states");
    v("min_speed", min_speed, "speed (m/s) below which agents stand still");
    v("include_static", include_static, "include static objects");
  }
  bool IsValid(std::string* error) const;
};

class ConstantVelocityPredictor : public OccupancyPredictor {
 public:
  explicit ConstantVelocityPredictor(ConstantVelocityOptions options);
  std::string_view name() const override { return "constant_velocity"; }
  const OccupancyGridOptions& grid_options() const override { return options_.grid; }
  void Predict(const PlannerInput& input, std::vector<float>* occupancy) override;
  // The same into num_slices x cells floats at `out` (the U-Net's input planes, without a copy).
  void PredictInto(const PlannerInput& input, float* out);

 private:
  struct Motion {
    double x, y, heading, course, speed, yaw_rate, half_length, half_width;
    bool is_static;
  };
  Motion MotionOf(const ObservedAgent& agent, const Pose2& ego) const;
  // Multiplies the "free" slice by (1 - p_a) for one agent at time t.
  void Accumulate(const Motion& m, double t, float* free_slice) const;

  ConstantVelocityOptions options_;
  std::vector<float> phi_table_;  // Phi on [-kPhiRange, kPhiRange]
};

}  // namespace g2dp
