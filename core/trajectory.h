// A planned trajectory: poses (rear axle, x, y, heading) at a fixed time step, pose 0 being the
// current state, plus the derived kinematics and the (x, y, cos, sin) ego-centric representation
// that the diffusion model generates.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/geometry.h"

namespace g2dp {

// d E / d pose for every pose: columns (x, y, heading), rows match Trajectory::poses.
using TrajectoryGradient = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
// Rows (x, y, cos heading, sin heading), one per pose.
using EgoCentricStates = Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>;

struct Trajectory {
  double dt = 0.1;          // s between poses
  double start_time = 0.0;  // s, time of pose 0
  std::vector<Pose2> poses;

  int size() const { return static_cast<int>(poses.size()); }
  bool empty() const { return poses.empty(); }
  double duration() const { return poses.empty() ? 0.0 : (poses.size() - 1) * dt; }

  // Signed speed along the heading, v_k = ((p_{k+1} - p_{k-1}) / (2 dt)) . (cos, sin)(theta_k),
  // one-sided differences at the ends.
  std::vector<double> Speeds() const;
  // a_k = d v / dt by the same differences applied to Speeds().
  std::vector<double> Accelerations() const;
  // j_k = d a / dt.
  std::vector<double> Jerks() const;
  // omega_k = d theta / dt with wrapped differences.
  std::vector<double> YawRates() const;

  // Pose at time t (absolute, same clock as start_time), linear in position and wrapped-linear in
  // heading; clamped to the first / last pose outside the trajectory.
  Pose2 PoseAtTime(double t) const;
  // The same trajectory resampled at step `new_dt` over the same duration.
  Trajectory Resampled(double new_dt) const;

  // Poses expressed in the frame `origin` as (x, y, cos, sin) rows.
  EgoCentricStates ToEgoCentric(const Pose2& origin) const;
  // Inverse of ToEgoCentric; headings from atan2(sin, cos), so (cos, sin) need not be unit.
  static Trajectory FromEgoCentric(const EgoCentricStates& states, const Pose2& origin, double dt,
                                   double start_time = 0.0);
  // Poses expressed in the frame `origin`.
  Trajectory InFrame(const Pose2& origin) const;
  // Poses of a trajectory given in the frame `origin`, mapped back to the global frame.
  Trajectory ToGlobalFrom(const Pose2& origin) const;
};

}  // namespace g2dp
