// nuPlan's LQR trajectory tracker (nuplan_metrics.md 1.4), allocation-free after warm-up.
//
// At time t, for ego state x and planned trajectory P:
//  1. errors at the reference pose P(t): e_y = -(x-xr) sin(thr) + (y-yr) cos(thr),
//     e_th = wrap(th - thr), v0 = rear-axle longitudinal speed, lateral state [e_y, e_th, delta];
//  2. P resampled at 0.1 s from its start (end exclusive, plus one sample if it lands on or before
//     the end): N poses, M = N-1 displacements;
//  3. velocity fit: min sum_k |dt v_k (cos, sin)(th_k) - dp_k|^2 + 1e-4 |D a|^2, a_j = dv/dt;
//  4. curvature fit: min sum_k (v_k dt kappa_k - dth_k)^2 + 1e-10 kappa_0^2 + 1e-2 |dkappa/dt|^2;
//     both solved as banded normal equations in (v_k) / (kappa_k), which have the same minimiser
//     as nuPlan's pinv over (v0, a) / (kappa0, kappa rates);
//  5. v_ref = interp(t + 1 s) of v, kappa_ref_k = interp(t + k 0.1 s), k = 0..9;
//  6. stopping: v_ref <= 0.2 and v0 <= 0.2 -> a = -0.5 (v0 - v_ref), steering rate 0;
//  7. else a = 10 / 11 (v_ref - v0) (one-step LQR, A = 1, B = horizon dt);
//  8. lateral one-step LQR over the 10 composed linearised steps, Q = diag(1, 10, 0), R = 1.
#pragma once

#include <string>
#include <vector>

#include "core/agent.h"
#include "core/trajectory.h"

namespace g2dp {

struct LqrTrackerOptions {
  double q_longitudinal = 10.0;
  double r_longitudinal = 1.0;
  double q_lateral_error = 1.0;
  double q_heading_error = 10.0;
  double q_steering = 0.0;
  double r_lateral = 1.0;
  double discretization_time = 0.1;  // s
  int tracking_horizon = 10;         // steps
  double jerk_penalty = 1e-4;
  double curvature_rate_penalty = 1e-2;
  double initial_curvature_penalty = 1e-10;
  double stopping_proportional_gain = 0.5;
  double stopping_velocity = 0.2;  // m/s

  template <typename V>
  void Visit(V& v) {
    v("q_longitudinal", q_longitudinal, "longitudinal LQR state weight");
    v("r_longitudinal", r_longitudinal, "longitudinal LQR input weight");
    v("q_lateral_error", q_lateral_error, "lateral LQR weight on the lateral error");
    v("q_heading_error", q_heading_error, "lateral LQR weight on the heading error");
    v("q_steering", q_steering, "lateral LQR weight on the steering angle");
    v("r_lateral", r_lateral, "lateral LQR input weight");
    v("discretization_time", discretization_time, "reference resampling step (s)");
    v("tracking_horizon", tracking_horizon, "LQR horizon (steps)");
    v("jerk_penalty", jerk_penalty, "velocity fit regulariser");
    v("curvature_rate_penalty", curvature_rate_penalty, "curvature fit regulariser");
    v("initial_curvature_penalty", initial_curvature_penalty, "curvature fit kappa0 regulariser");
    v("stopping_proportional_gain", stopping_proportional_gain, "stopping controller gain");
    v("stopping_velocity", stopping_velocity, "stopping branch threshold (m/s)");
  }
  bool IsValid(std::string* error) const;
};

struct TrackerCommand {
  double acceleration = 0.0;   // rear-axle longitudinal (m/s^2)
  double steering_rate = 0.0;  // tire steering rate (rad/s)
};

class LqrTracker {
 public:
  explicit LqrTracker(const LqrTrackerOptions& options = {}, double wheel_base = 3.089);

  // The command at time `time` (same clock as trajectory.start_time) for the ego `state`.
  // The trajectory needs at least 2 poses.
  TrackerCommand Track(double time, const EgoState& state, const Trajectory& trajectory);

  // The same command split in two, for tracking one trajectory over many steps (a rollout):
  // Fit resamples `trajectory` and fits its velocity and curvature profiles, which depend on the
  // trajectory alone; TrackFitted is Track against the last fitted trajectory (which must still
  // be alive). Track(t, s, traj) == (Fit(traj), TrackFitted(t, s)).
  void Fit(const Trajectory& trajectory);
  TrackerCommand TrackFitted(double time, const EgoState& state);

  // The fitted profiles of the last call (for tests): v_k and kappa_k at the resampled times.
  const std::vector<double>& velocity_profile() const { return velocity_; }
  const std::vector<double>& curvature_profile() const { return curvature_; }
  const std::vector<double>& sample_times() const { return times_; }

 private:
  void Resample(const Trajectory& trajectory);
  void FitVelocity();
  void FitCurvature();
  double LateralCommand(const double x0[3], double v0, double accel,
                        const std::vector<double>& ref_curvature) const;

  LqrTrackerOptions options_;
  double wheel_base_;
  // Scratch buffers reused across calls.
  std::vector<double> times_;
  std::vector<Pose2> poses_;
  std::vector<double> velocity_, curvature_, ref_curvature_;
  std::vector<double> band_, rhs_;
  const Trajectory* fitted_ = nullptr;  // the trajectory of the last Fit
};

// Solves the symmetric positive-definite banded system H x = rhs in place (rhs becomes x). `band`
// holds n rows of (bandwidth + 1) entries: band[i * (w + 1) + j] = H(i, i + j). Returns false when
// H is not positive definite.
bool SolveBandedSpd(int n, int bandwidth, std::vector<double>* band, std::vector<double>* rhs);

}  // namespace g2dp
