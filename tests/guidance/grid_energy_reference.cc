// The plain evaluation of the grid energy (see grid_energy_reference.h).
#include "tests/guidance/grid_energy_reference.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "occupancy/cost_volume.h"

namespace g2dp {

bool EvaluateGridEnergyReference(const CostVolume& volume, const std::vector<Vec2>& lattice,
                                 FootprintAggregation aggregation, int k, const Trajectory& x,
                                 double* value, TrajectoryGradient* grad,
                                 std::vector<double>* pose_costs) {
  const int n = static_cast<int>(lattice.size());
  const int count = aggregation == FootprintAggregation::kTopK
                        ? std::min(k, n)
                        : (aggregation == FootprintAggregation::kMax ? 1 : n);
  if (grad) grad->setZero(x.size(), 3);
  if (pose_costs) pose_costs->assign(x.size(), 0.0);
  std::vector<CostSample> samples(n);
  std::vector<double> d_dtheta(n);
  std::vector<int> order(n);
  const double tau_per_pose = x.dt / volume.slice_dt();
  double total = 0.0;
  for (int p = 1; p < x.size(); ++p) {
    const Pose2& pose = x.poses[p];
    if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.heading)) {
      return false;
    }
    const double c = std::cos(pose.heading), s = std::sin(pose.heading);
    for (int i = 0; i < n; ++i) {
      const double ru = c * lattice[i].x() - s * lattice[i].y();  // R(theta) o_i
      const double rv = s * lattice[i].x() + c * lattice[i].y();
      samples[i] = volume.Query(p * tau_per_pose, pose.x + ru, pose.y + rv);
      d_dtheta[i] = -samples[i].d_dx * rv + samples[i].d_dy * ru;
    }
    std::iota(order.begin(), order.end(), 0);
    if (count < n) {
      std::nth_element(order.begin(), order.begin() + count - 1, order.end(),
                       [&](int a, int b) { return samples[a].value > samples[b].value; });
    }
    double sum = 0.0, gx = 0.0, gy = 0.0, gh = 0.0;
    for (int j = 0; j < count; ++j) {
      const int i = order[j];
      sum += samples[i].value;
      gx += samples[i].d_dx;
      gy += samples[i].d_dy;
      gh += d_dtheta[i];
    }
    if (grad) {
      (*grad)(p, 0) = gx / count;
      (*grad)(p, 1) = gy / count;
      (*grad)(p, 2) = gh / count;
    }
    if (pose_costs) (*pose_costs)[p] = sum / count;
    total += sum / count;
  }
  *value = total;
  return std::isfinite(total);
}

}  // namespace g2dp
