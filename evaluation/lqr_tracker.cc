// LQR tracker (see lqr_tracker.h).
#include "evaluation/lqr_tracker.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace g2dp {
namespace {

// np.interp: linear, clamped to the end values. xs ascending.
double Interp(double x, const double* xs, const double* ys, int n) {
  if (n <= 0) return 0.0;
  if (x <= xs[0]) return ys[0];
  if (x >= xs[n - 1]) return ys[n - 1];
  const int i = static_cast<int>(std::upper_bound(xs, xs + n, x) - xs) - 1;
  const double a = (x - xs[i]) / (xs[i + 1] - xs[i]);
  return ys[i] + a * (ys[i + 1] - ys[i]);
}

}  // namespace

bool LqrTrackerOptions::IsValid(std::string* error) const {
  if (!(discretization_time > 0.0) || tracking_horizon < 1) {
    if (error) *error = "discretization_time must be positive and tracking_horizon >= 1";
    return false;
  }
  if (q_longitudinal < 0 || r_longitudinal <= 0 || r_lateral <= 0 || q_lateral_error < 0 ||
      q_heading_error < 0 || q_steering < 0 || jerk_penalty < 0 || curvature_rate_penalty <= 0 ||
      initial_curvature_penalty <= 0) {
    if (error) *error = "weights must be non-negative (input weights and regularisers positive)";
    return false;
  }
  return true;
}

bool SolveBandedSpd(int n, int w, std::vector<double>* band_ptr, std::vector<double>* rhs_ptr) {
  std::vector<double>& b = *band_ptr;
  std::vector<double>& r = *rhs_ptr;
  const int s = w + 1;
  // In-place banded Cholesky: H = L L^T, L(i + j, i) stored at band[i * s + j].
  for (int i = 0; i < n; ++i) {
    double d = b[i * s];
    for (int k = std::max(0, i - w); k < i; ++k) d -= b[k * s + (i - k)] * b[k * s + (i - k)];
    if (!(d > 0.0)) return false;
    d = std::sqrt(d);
    b[i * s] = d;
    for (int j = 1; j <= w && i + j < n; ++j) {
      double v = b[i * s + j];
      for (int k = std::max(0, i + j - w); k < i; ++k) {
        v -= b[k * s + (i - k)] * b[k * s + (i + j - k)];
      }
      b[i * s + j] = v / d;
    }
  }
  for (int i = 0; i < n; ++i) {  // L y = r
    double v = r[i];
    for (int k = std::max(0, i - w); k < i; ++k) v -= b[k * s + (i - k)] * r[k];
    r[i] = v / b[i * s];
  }
  for (int i = n - 1; i >= 0; --i) {  // L^T x = y
    double v = r[i];
    for (int j = 1; j <= w && i + j < n; ++j) v -= b[i * s + j] * r[i + j];
    r[i] = v / b[i * s];
  }
  return true;
}

LqrTracker::LqrTracker(const LqrTrackerOptions& options, double wheel_base)
    : options_(options), wheel_base_(wheel_base) {}

void LqrTracker::Resample(const Trajectory& trajectory) {
  const long long start_us = std::llround(trajectory.start_time * 1e6);
  const long long end_us = std::llround((trajectory.start_time + trajectory.duration()) * 1e6);
  const long long delta_us = static_cast<long long>(options_.discretization_time * 1e6);
  times_.clear();
  poses_.clear();
  long long t = start_us;
  for (; t < end_us; t += delta_us) times_.push_back(t * 1e-6);
  if (times_.empty() || t <= end_us) times_.push_back(t * 1e-6);
  if (times_.size() < 2) times_.push_back((start_us + delta_us) * 1e-6);
  for (double time : times_) poses_.push_back(trajectory.PoseAtTime(time));
}

void LqrTracker::FitVelocity() {
  const int m = static_cast<int>(poses_.size()) - 1;
  const double dt = options_.discretization_time;
  const double lambda = options_.jerk_penalty / (dt * dt);
  band_.assign(3 * m, 0.0);
  rhs_.assign(m, 0.0);
  for (int k = 0; k < m; ++k) {
    const double dx = poses_[k + 1].x - poses_[k].x;
    const double dy = poses_[k + 1].y - poses_[k].y;
    band_[3 * k] += dt * dt;
    rhs_[k] = dt * (std::cos(poses_[k].heading) * dx + std::sin(poses_[k].heading) * dy);
  }
  // lambda / dt^2 * sum_j (v_j - 2 v_{j+1} + v_{j+2})^2.
  const double c[3] = {1.0, -2.0, 1.0};
  for (int j = 0; j + 2 < m; ++j) {
    for (int p = 0; p < 3; ++p) {
      for (int q = p; q < 3; ++q) band_[3 * (j + p) + (q - p)] += lambda * c[p] * c[q];
    }
  }
  SolveBandedSpd(m, 2, &band_, &rhs_);
  velocity_.assign(rhs_.begin(), rhs_.end());
}

void LqrTracker::FitCurvature() {
  const int m = static_cast<int>(poses_.size()) - 1;
  const double dt = options_.discretization_time;
  const double lambda = options_.curvature_rate_penalty / (dt * dt);
  band_.assign(2 * m, 0.0);
  rhs_.assign(m, 0.0);
  for (int k = 0; k < m; ++k) {
    const double a = velocity_[k] * dt;
    const double dtheta = WrapAngle(poses_[k + 1].heading - poses_[k].heading);
    band_[2 * k] += a * a;
    rhs_[k] = a * dtheta;
  }
  band_[0] += options_.initial_curvature_penalty;
  for (int j = 0; j + 1 < m; ++j) {
    band_[2 * j] += lambda;
    band_[2 * (j + 1)] += lambda;
    band_[2 * j + 1] -= lambda;
  }
  SolveBandedSpd(m, 1, &band_, &rhs_);
  curvature_.assign(rhs_.begin(), rhs_.end());
}

double LqrTracker::LateralCommand(const double x0[3], double v0, double accel,
                                  const std::vector<double>& ref_curvature) const {
  const double dt = options_.discretization_time;
  double a[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  double b[3] = {0, 0, 0};
  double g[3] = {0, 0, 0};
  for (int k = 0; k < options_.tracking_horizon; ++k) {
    const double v = v0 + k * accel * dt;
    const double a01 = v * dt;
    const double a12 = v * dt / wheel_base_;
    // A_k = I + a01 e0 e1^T + a12 e1 e2^T: row0 += a01 row1, row1 += a12 row2 (row1 first).
    for (int c = 0; c < 3; ++c) {
      a[0][c] += a01 * a[1][c];
      a[1][c] += a12 * a[2][c];
    }
    b[0] += a01 * b[1];
    b[1] += a12 * b[2];
    b[2] += dt;
    g[0] += a01 * g[1];
    g[1] += a12 * g[2];
    g[1] += -v * ref_curvature[k] * dt;
  }
  double e[3];
  for (int r = 0; r < 3; ++r) e[r] = a[r][0] * x0[0] + a[r][1] * x0[1] + a[r][2] * x0[2] + g[r];
  e[1] = WrapAngle(e[1]);
  e[2] = WrapAngle(e[2]);
  const double q[3] = {options_.q_lateral_error, options_.q_heading_error, options_.q_steering};
  double btqb = 0.0, btqe = 0.0;
  for (int r = 0; r < 3; ++r) {
    btqb += b[r] * q[r] * b[r];
    btqe += b[r] * q[r] * e[r];
  }
  return -btqe / (btqb + options_.r_lateral);
}

TrackerCommand LqrTracker::Track(double time, const EgoState& state, const Trajectory& trajectory) {
  Fit(trajectory);
  return TrackFitted(time, state);
}

void LqrTracker::Fit(const Trajectory& trajectory) {
  Resample(trajectory);
  FitVelocity();
  FitCurvature();
  fitted_ = &trajectory;
}

TrackerCommand LqrTracker::TrackFitted(double time, const EgoState& state) {
  if (fitted_ == nullptr) throw std::logic_error("LqrTracker::TrackFitted before Fit");
  TrackerCommand command;
  const Pose2 ref = fitted_->PoseAtTime(time);
  const double ex = state.pose.x - ref.x;
  const double ey = state.pose.y - ref.y;
  const double x0[3] = {-ex * std::sin(ref.heading) + ey * std::cos(ref.heading),
                        WrapAngle(state.pose.heading - ref.heading), state.steering_angle};
  const double v0 = state.vx;
  const int m = static_cast<int>(velocity_.size());
  const double dt = options_.discretization_time;
  const double v_ref =
      Interp(time + options_.tracking_horizon * dt, times_.data(), velocity_.data(), m);
  ref_curvature_.resize(options_.tracking_horizon);
  for (int k = 0; k < options_.tracking_horizon; ++k) {
    ref_curvature_[k] = Interp(time + k * dt, times_.data(), curvature_.data(), m);
  }
  if (v_ref <= options_.stopping_velocity && v0 <= options_.stopping_velocity) {
    command.acceleration = -options_.stopping_proportional_gain * (v0 - v_ref);
    command.steering_rate = 0.0;
    return command;
  }
  const double b_lon = options_.tracking_horizon * dt;
  const double q = options_.q_longitudinal;
  command.acceleration =
      -(b_lon * q) / (b_lon * q * b_lon + options_.r_longitudinal) * (v0 - v_ref);
  command.steering_rate = LateralCommand(x0, v0, command.acceleration, ref_curvature_);
  return command;
}

}  // namespace g2dp
