// Dense cost-volume energy (see grid_energy.h).
#include "guidance/grid_energy.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "core/near_miss.h"
#include "occupancy/cost_volume.h"

namespace g2dp {
namespace {

std::vector<Vec2> FootprintLattice(const VehicleParameters& vehicle, double spacing,
                                   double inflation) {
  const double length = vehicle.length() + 2.0 * inflation;
  const double width = vehicle.width + 2.0 * inflation;
  const int nu = std::max(1, static_cast<int>(std::lround(length / spacing)));
  const int nv = std::max(1, static_cast<int>(std::lround(width / spacing)));
  const double du = length / nu;
  const double dv = width / nv;
  const double center = vehicle.rear_axle_to_center();
  std::vector<Vec2> points;
  points.reserve(static_cast<size_t>(nu) * nv);
  for (int a = 0; a < nu; ++a) {
    for (int b = 0; b < nv; ++b) {
      points.emplace_back(center - length / 2.0 + (a + 0.5) * du, -width / 2.0 + (b + 0.5) * dv);
    }
  }
  return points;
}

}  // namespace

const char* FootprintAggregationToString(FootprintAggregation aggregation) {
  switch (aggregation) {
    case FootprintAggregation::kTopK:
      return "topk";
    case FootprintAggregation::kMean:
      return "mean";
    case FootprintAggregation::kMax:
      return "max";
  }
  return "unknown";
}

FootprintAggregation StringToFootprintAggregation(const std::string& name) {
  if (name == "topk") return FootprintAggregation::kTopK;
  if (name == "mean") return FootprintAggregation::kMean;
  if (name == "max") return FootprintAggregation::kMax;
  throw std::invalid_argument("unknown footprint aggregation '" + name + "'" +
                              DidYouMean(name, {"topk", "mean", "max"}) +
                              "; known: topk, mean, max");
}

bool GridEnergy::Options::IsValid(std::string* error) const {
  try {
    StringToFootprintAggregation(aggregation);
  } catch (const std::invalid_argument& e) {
    *error = e.what();
    return false;
  }
  if (k < 1) {
    *error = "k must be >= 1, got " + std::to_string(k);
    return false;
  }
  if (!(lattice_spacing >= 0.0) || !(inflation >= 0.0)) {
    *error = "lattice_spacing and inflation must be >= 0";
    return false;
  }
  return true;
}

GridEnergy::GridEnergy(std::shared_ptr<const CostVolume> cost_volume,
                       const VehicleParameters& vehicle, const Options& options)
    : cost_volume_(std::move(cost_volume)) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("grid energy: " + error);
  if (!cost_volume_) throw std::invalid_argument("grid energy: the context has no cost volume");
  aggregation_ = StringToFootprintAggregation(options.aggregation);
  const double spacing =
      options.lattice_spacing > 0.0 ? options.lattice_spacing : cost_volume_->spec().resolution;
  lattice_ = FootprintLattice(vehicle, spacing, options.inflation);
  const int n = static_cast<int>(lattice_.size());
  k_ = aggregation_ == FootprintAggregation::kTopK
           ? std::min(options.k, n)
           : (aggregation_ == FootprintAggregation::kMax ? 1 : n);
  values_.resize(n);
  d_dx_.resize(n);
  d_dy_.resize(n);
  d_dtheta_.resize(n);
  order_.resize(n);
}

double GridEnergy::PoseCost(double tau, const Pose2& pose, double* grad_row) const {
  const double c = std::cos(pose.heading);
  const double s = std::sin(pose.heading);
  const int n = static_cast<int>(lattice_.size());
  const CostVolume& volume = *cost_volume_;
  for (int i = 0; i < n; ++i) {
    const double ru = c * lattice_[i].x() - s * lattice_[i].y();  // R(theta) o_i
    const double rv = s * lattice_[i].x() + c * lattice_[i].y();
    const CostSample sample = volume.Query(tau, pose.x + ru, pose.y + rv);
    values_[i] = sample.value;
    d_dx_[i] = sample.d_dx;
    d_dy_[i] = sample.d_dy;
    d_dtheta_[i] = -sample.d_dx * rv + sample.d_dy * ru;  // grad psi . R'(theta) o_i
  }
  int* first = order_.data();
  std::iota(first, first + n, 0);
  if (k_ < n) {
    std::nth_element(first, first + k_ - 1, first + n,
                     [this](int a, int b) { return values_[a] > values_[b]; });
  }
  double sum = 0.0, gx = 0.0, gy = 0.0, gh = 0.0;
  for (int j = 0; j < k_; ++j) {
    const int i = first[j];
    sum += values_[i];
    gx += d_dx_[i];
    gy += d_dy_[i];
    gh += d_dtheta_[i];
  }
  const double inv_k = 1.0 / k_;
  if (grad_row != nullptr) {
    grad_row[0] = gx * inv_k;
    grad_row[1] = gy * inv_k;
    grad_row[2] = gh * inv_k;
  }
  return sum * inv_k;
}

bool GridEnergy::Evaluate(const Trajectory& x, double* value, TrajectoryGradient* grad) const {
  if (grad) grad->setZero(x.size(), 3);
  pose_costs_.assign(x.size(), 0.0);
  const double tau_per_pose = x.dt / cost_volume_->slice_dt();
  double total = 0.0;
  for (int k = 1; k < x.size(); ++k) {
    const Pose2& pose = x.poses[k];
    if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.heading)) {
      return false;
    }
    pose_costs_[k] = PoseCost(k * tau_per_pose, pose, grad ? grad->row(k).data() : nullptr);
    total += pose_costs_[k];
  }
  *value = total;
  return std::isfinite(total);
}

}  // namespace g2dp
