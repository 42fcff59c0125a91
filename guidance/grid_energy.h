// The dense cost-volume energy of G2DP (paper section III.C, eqs. footprint-cost and
// trajectory-energy).
//
// For every future pose k = 1..N of a trajectory (pose 0, the current state, is fixed and costs
// nothing) the ego's oriented footprint is sampled on a lattice of points o_i = (u_i, v_i) in the
// body frame (u along the heading from the rear axle, v to the left):
//
//   p_i(x_k) = (x_k, y_k) + R(theta_k) o_i,       psi_i = psi_tau(p_i),   tau = k dt / slice_dt
//
// read by bilinear CostVolume::Query (fractional tau interpolates between slices; clamped to
// [1, T]). The footprint cost aggregates the sampled values:
//
//   topk: c_k = (1/K) sum of the K largest psi_i      mean: (1/n) sum psi_i      max: max psi_i
//
// and E(x) = sum_k c_k. The gradient is analytic, with the selected set held fixed:
//
//   dc_k/d(x, y)    = (1/K) sum_{i in top-K} grad psi(p_i)
//   dc_k/d theta_k  = (1/K) sum_{i in top-K} grad psi(p_i) . R'(theta_k) o_i.
//
// The lattice: a rectangle of length L = vehicle length + 2 inflation and width W = vehicle
// width + 2 inflation, centred rear_axle_to_center() ahead of the rear axle, split into
// nu = max(1, round(L / s)) x nv = max(1, round(W / s)) equal cells of side ~ s (the lattice
// spacing, by default the cost volume's resolution), one point at each cell centre. Pacifica at
// s = 0.25 m: 21 x 9 = 189 points.
//
// Not thread-safe: Evaluate reuses member scratch buffers (one term per planning call and thread).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/agent.h"
#include "core/energy.h"

namespace g2dp {

class CostVolume;

enum class FootprintAggregation { kTopK, kMean, kMax };
const char* FootprintAggregationToString(FootprintAggregation aggregation);
FootprintAggregation StringToFootprintAggregation(const std::string& name);  // throws naming it

class GridEnergy : public EnergyTerm {
 public:
  struct Options {
    std::string aggregation = "topk";
    int k = 15;
    double lattice_spacing = 0.0;  // m; 0 means the cost volume's resolution
    double inflation = 0.0;        // m added on every side of the footprint

    template <typename V>
    void Visit(V& v) {
      v("aggregation", aggregation, "footprint aggregation: topk | mean | max");
      v("k", k, "number of largest footprint costs averaged by topk");
      v("lattice_spacing", lattice_spacing, "m between footprint samples, 0 = grid resolution");
      v("inflation", inflation, "m added on every side of the ego footprint");
    }
    bool IsValid(std::string* error) const;
  };

  // Throws std::invalid_argument when `cost_volume` is null or the options are invalid.
  GridEnergy(std::shared_ptr<const CostVolume> cost_volume, const VehicleParameters& vehicle,
             const Options& options);

  std::string_view name() const override { return "grid"; }
  bool Evaluate(const Trajectory& x, double* value, TrajectoryGradient* grad) const override;

  // Body-frame lattice points (u from the rear axle along the heading, v to the left).
  const std::vector<Vec2>& lattice() const { return lattice_; }
  // Footprint cost c_k of each pose at the last Evaluate (index 0 unused, 0).
  const std::vector<double>& last_pose_costs() const { return pose_costs_; }

 private:
  // c_k at one pose; accumulates its gradient into grad_row (x, y, heading) when not null.
  double PoseCost(double tau, const Pose2& pose, double* grad_row) const;

  std::shared_ptr<const CostVolume> cost_volume_;
  FootprintAggregation aggregation_;
  int k_;
  std::vector<Vec2> lattice_;
  // Scratch, one entry per lattice point: cost, its gradient, and d psi / d theta.
  mutable std::vector<double> values_, d_dx_, d_dy_, d_dtheta_;
  mutable std::vector<int> order_;
  mutable std::vector<double> pose_costs_;
};

}  // namespace g2dp
