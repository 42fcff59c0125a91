// Kinematic bicycle and two-stage controller (see controller.h).
#include "evaluation/controller.h"

#include <algorithm>
#include <cmath>

namespace g2dp {
namespace {

// numpy-style principal value into [-pi, pi).
double PrincipalValue(double angle) {
  double r = std::fmod(angle + kPi, 2.0 * kPi);
  if (r < 0.0) r += 2.0 * kPi;
  return r - kPi;
}

}  // namespace

bool KinematicBicycleOptions::IsValid(std::string* error) const {
  if (accel_time_constant < 0 || steering_time_constant < 0 || !(max_steering_angle > 0)) {
    if (error) *error = "time constants must be >= 0 and max_steering_angle > 0";
    return false;
  }
  return true;
}

EgoState PropagateBicycle(const EgoState& state, const TrackerCommand& command, double h,
                          const VehicleParameters& vehicle,
                          const KinematicBicycleOptions& options) {
  const double accel =
      state.ax + h / (h + options.accel_time_constant) * (command.acceleration - state.ax);
  const double delta = state.steering_angle;
  const double ideal_delta = delta + h * command.steering_rate;
  const double target_delta =
      delta + h / (h + options.steering_time_constant) * (ideal_delta - delta);
  const double steering_rate = (target_delta - delta) / h;
  const double v = state.vx;
  const double L = vehicle.wheel_base;
  EgoState next;
  next.time = state.time + h;
  next.pose.x = state.pose.x + v * std::cos(state.pose.heading) * h;
  next.pose.y = state.pose.y + v * std::sin(state.pose.heading) * h;
  next.pose.heading = PrincipalValue(state.pose.heading + v * std::tan(delta) / L * h);
  next.vx = v + accel * h;
  next.vy = 0.0;
  next.steering_angle = std::clamp(delta + steering_rate * h, -options.max_steering_angle,
                                   options.max_steering_angle);
  next.yaw_rate = next.vx * std::tan(next.steering_angle) / L;
  next.yaw_acceleration = (next.yaw_rate - state.yaw_rate) / h;
  next.ax = accel;
  next.ay = 0.0;
  next.steering_rate = steering_rate;
  return next;
}

TwoStageController::TwoStageController(const VehicleParameters& vehicle,
                                       const ControllerOptions& options)
    : vehicle_(vehicle), options_(options), tracker_(options.tracker, vehicle.wheel_base) {}

EgoState TwoStageController::Step(const EgoState& state, const Trajectory& trajectory,
                                  double next_time) {
  const TrackerCommand command = tracker_.Track(state.time, state, trajectory);
  EgoState next =
      PropagateBicycle(state, command, next_time - state.time, vehicle_, options_.bicycle);
  next.time = next_time;
  return next;
}

void TwoStageController::Rollout(const EgoState& state, const Trajectory& trajectory, int steps,
                                 double dt, std::vector<EgoState>* out) {
  out->resize(steps + 1);
  (*out)[0] = state;
  tracker_.Fit(trajectory);
  for (int k = 0; k < steps; ++k) {
    const EgoState& now = (*out)[k];
    const double next_time = state.time + (k + 1) * dt;
    const TrackerCommand command = tracker_.TrackFitted(now.time, now);
    (*out)[k + 1] =
        PropagateBicycle(now, command, next_time - now.time, vehicle_, options_.bicycle);
    (*out)[k + 1].time = next_time;
  }
}

}  // namespace g2dp
