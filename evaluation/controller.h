// The two-stage ego controller (nuplan_metrics.md 1.4): the LQR tracker computes a command, the
// kinematic bicycle (rear-axle reference) with first-order actuation lags propagates the state:
//   a'  = a + h / (h + tau_a) (a_cmd - a)
//   delta_target = delta + h / (h + tau_d) (h rate_cmd),  rate' = (delta_target - delta) / h
//   x += v cos(th) h, y += v sin(th) h, th = wrap(th + v tan(delta) / L h) into [-pi, pi)
//   v += a' h (no clamp), delta = clip(delta + rate' h, +-max), omega' = v tan(delta) / L,
//   alpha = (omega' - omega) / h; lateral velocity and acceleration 0.
#pragma once

#include <string>

#include "evaluation/lqr_tracker.h"

namespace g2dp {

struct KinematicBicycleOptions {
  double accel_time_constant = 0.2;      // s
  double steering_time_constant = 0.05;  // s
  double max_steering_angle = kPi / 3.0;

  template <typename V>
  void Visit(V& v) {
    v("accel_time_constant", accel_time_constant, "acceleration lag (s)");
    v("steering_time_constant", steering_time_constant, "steering lag (s)");
    v("max_steering_angle", max_steering_angle, "steering limit (rad)");
  }
  bool IsValid(std::string* error) const;
};

// One propagation step of duration h > 0.
EgoState PropagateBicycle(const EgoState& state, const TrackerCommand& command, double h,
                          const VehicleParameters& vehicle,
                          const KinematicBicycleOptions& options = {});

struct ControllerOptions {
  LqrTrackerOptions tracker;
  KinematicBicycleOptions bicycle;
  template <typename V>
  void Visit(V& v) {
    v("tracker", tracker, "LQR tracker");
    v("bicycle", bicycle, "kinematic bicycle");
  }
};

class TwoStageController {
 public:
  explicit TwoStageController(const VehicleParameters& vehicle,
                              const ControllerOptions& options = {});
  // The ego state at `next_time` after tracking `trajectory` from `state` (at state.time).
  EgoState Step(const EgoState& state, const Trajectory& trajectory, double next_time);
  // Rolls the controller out along `trajectory` from `state` for `steps` steps of `dt`, writing
  // steps + 1 states (the first is `state`) into `out` (resized; reuse it to avoid allocation).
  // Identical to repeated Step calls; the tracker fits the trajectory's profiles once.
  void Rollout(const EgoState& state, const Trajectory& trajectory, int steps, double dt,
               std::vector<EgoState>* out);

 private:
  VehicleParameters vehicle_;
  ControllerOptions options_;
  LqrTracker tracker_;
};

}  // namespace g2dp
