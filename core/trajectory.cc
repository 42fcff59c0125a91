// Trajectory kinematics, interpolation and frame changes (see trajectory.h).
#include "core/trajectory.h"

#include <algorithm>
#include <cmath>

namespace g2dp {
namespace {

// d f / dt by central differences, one-sided at the ends; zeros for fewer than two samples.
std::vector<double> Differentiate(const std::vector<double>& f, double dt) {
  const size_t n = f.size();
  std::vector<double> out(n, 0.0);
  if (n < 2) return out;
  out[0] = (f[1] - f[0]) / dt;
  out[n - 1] = (f[n - 1] - f[n - 2]) / dt;
  for (size_t k = 1; k + 1 < n; ++k) out[k] = (f[k + 1] - f[k - 1]) / (2.0 * dt);
  return out;
}

}  // namespace

std::vector<double> Trajectory::Speeds() const {
  const size_t n = poses.size();
  std::vector<double> v(n, 0.0);
  if (n < 2) return v;
  for (size_t k = 0; k < n; ++k) {
    const size_t lo = k == 0 ? 0 : k - 1;
    const size_t hi = k + 1 == n ? n - 1 : k + 1;
    const double span = (hi - lo) * dt;
    const double vx = (poses[hi].x - poses[lo].x) / span;
    const double vy = (poses[hi].y - poses[lo].y) / span;
    v[k] = vx * std::cos(poses[k].heading) + vy * std::sin(poses[k].heading);
  }
  return v;
}

std::vector<double> Trajectory::Accelerations() const { return Differentiate(Speeds(), dt); }

std::vector<double> Trajectory::Jerks() const { return Differentiate(Accelerations(), dt); }

std::vector<double> Trajectory::YawRates() const {
  const size_t n = poses.size();
  std::vector<double> w(n, 0.0);
  if (n < 2) return w;
  for (size_t k = 0; k < n; ++k) {
    const size_t lo = k == 0 ? 0 : k - 1;
    const size_t hi = k + 1 == n ? n - 1 : k + 1;
    w[k] = WrapAngle(poses[hi].heading - poses[lo].heading) / ((hi - lo) * dt);
  }
  return w;
}

Pose2 Trajectory::PoseAtTime(double t) const {
  if (poses.empty()) return Pose2{};
  const double u = (t - start_time) / dt;
  if (!(u > 0.0)) return poses.front();
  const double last = static_cast<double>(poses.size() - 1);
  if (u >= last) return poses.back();
  const size_t i = static_cast<size_t>(std::floor(u));
  const double a = u - static_cast<double>(i);
  const Pose2& p0 = poses[i];
  const Pose2& p1 = poses[i + 1];
  return {p0.x + a * (p1.x - p0.x), p0.y + a * (p1.y - p0.y),
          WrapAngle(p0.heading + a * WrapAngle(p1.heading - p0.heading))};
}

Trajectory Trajectory::Resampled(double new_dt) const {
  Trajectory out;
  out.dt = new_dt;
  out.start_time = start_time;
  if (poses.empty() || !(new_dt > 0.0)) return out;
  const int count = static_cast<int>(std::floor(duration() / new_dt + 1e-9)) + 1;
  out.poses.reserve(count);
  for (int k = 0; k < count; ++k) out.poses.push_back(PoseAtTime(start_time + k * new_dt));
  return out;
}

EgoCentricStates Trajectory::ToEgoCentric(const Pose2& origin) const {
  EgoCentricStates states(poses.size(), 4);
  for (size_t k = 0; k < poses.size(); ++k) {
    const Pose2 p = ToLocal(origin, poses[k]);
    states.row(k) << p.x, p.y, std::cos(p.heading), std::sin(p.heading);
  }
  return states;
}

Trajectory Trajectory::FromEgoCentric(const EgoCentricStates& states, const Pose2& origin,
                                      double dt, double start_time) {
  Trajectory out;
  out.dt = dt;
  out.start_time = start_time;
  out.poses.reserve(states.rows());
  for (Eigen::Index k = 0; k < states.rows(); ++k) {
    const Pose2 local{states(k, 0), states(k, 1), std::atan2(states(k, 3), states(k, 2))};
    out.poses.push_back(ToGlobal(origin, local));
  }
  return out;
}

Trajectory Trajectory::InFrame(const Pose2& origin) const {
  Trajectory out = *this;
  for (Pose2& p : out.poses) p = ToLocal(origin, p);
  return out;
}

Trajectory Trajectory::ToGlobalFrom(const Pose2& origin) const {
  Trajectory out = *this;
  for (Pose2& p : out.poses) p = ToGlobal(origin, p);
  return out;
}

}  // namespace g2dp
