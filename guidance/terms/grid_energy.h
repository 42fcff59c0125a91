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
// A reframed volume (a prediction reused by a later call, occupancy/cost_volume.h) is read at the
// pose moved into the data's frame, (x_A, y_A) = R(f_theta) (x, y) + f, theta_A = theta +
// f_theta, tau_A = tau + d; then dc_k/d(x, y) = R(f_theta)^T dc_k/d(x_A, y_A) and dc_k/d theta =
// dc_k/d theta_A (the chain rule; exact for the stored field).
//
// The lattice: a rectangle of length L = vehicle length + 2 inflation and width W = vehicle
// width + 2 inflation, centred rear_axle_to_center() ahead of the rear axle, split into
// nu = max(1, round(L / s)) x nv = max(1, round(W / s)) equal cells of side ~ s (the lattice
// spacing, by default the cost volume's resolution), one point at each cell centre. Pacifica at
// s = 0.25 m: 21 x 9 = 189 points.
//
// Evaluation (the maths above, evaluated fast; guidance_bench BM_GridEnergyValueAndGradient):
// per pose the lattice is mapped to grid coordinates with one rotation of precomputed
// cell-unit offsets; when the footprint's four corner points lie inside the grid's interpolation
// interior every point is read without a bounds check (otherwise per point, with the outside
// convention of CostVolume::Query); the top-K set is found by nth_element over the few points at
// or above min_g max{psi_i : i = g mod G} (the smallest of G >= K strided group maxima, a lower
// bound of the K-th largest); the gradient is computed only for the K selected points. No
// allocation after construction. grid_energy_reference.h evaluates the same maths point by point.
//
// Not thread-safe: Evaluate reuses member scratch buffers (one term per planning call and thread).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/agent.h"
#include "core/energy.h"
#include "guidance/energy_context.h"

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
  // On the context's cost volume and vehicle.
  GridEnergy(const EnergyContext& context, const Options& options)
      : GridEnergy(context.cost_volume, context.vehicle, options) {}
  static ContextNeeds Needs(const Options&) {
    ContextNeeds needs;
    needs.cost_volume = true;
    return needs;
  }

  std::string_view name() const override { return "grid"; }
  bool Evaluate(const Trajectory& x, double* value, TrajectoryGradient* grad) const override;

  // Body-frame lattice points (u from the rear axle along the heading, v to the left).
  const std::vector<Vec2>& lattice() const { return lattice_; }
  // Footprint cost c_k of each pose at the last Evaluate (index 0 unused, 0).
  const std::vector<double>& last_pose_costs() const { return pose_costs_; }
  FootprintAggregation aggregation() const { return aggregation_; }
  // Points averaged per pose: min(k, lattice size) for topk, 1 for max, all for mean.
  int selected_points() const { return k_; }

 private:
  // Where one pose reads the volume: psi = (1 - w) slice0 + w slice1 (slice1 unused when w = 0).
  struct PoseSlices {
    const float* slice0 = nullptr;
    const float* slice1 = nullptr;
    double w = 0.0;
  };
  PoseSlices SlicesAt(double tau) const;
  // c_k at one pose; writes its gradient (x, y, heading) into grad_row when not null.
  double PoseCost(double tau, const Pose2& pose, double* grad_row) const;
  template <bool kChecked, bool kBlend>
  double PoseCostImpl(const PoseSlices& slices, double fx0, double fy0, double c, double s,
                      double* grad_row) const;
  // The k_ largest of values_[0..n) into chosen_[0..k_) (any order; ties broken arbitrarily).
  void SelectTopK() const;

  std::shared_ptr<const CostVolume> cost_volume_;
  FootprintAggregation aggregation_;
  int k_;
  std::vector<Vec2> lattice_;
  std::vector<double> cell_u_, cell_v_;  // lattice_ in grid cells (divided by the resolution)
  int corners_[4] = {0, 0, 0, 0};        // lattice indices of the footprint's corner points
  // Scratch: grid coordinates and cost of every lattice point, the strided group maxima, the
  // candidate / chosen indices.
  mutable std::vector<double> fx_, fy_, values_, group_max_;
  mutable std::vector<int> chosen_;
  mutable std::vector<double> pose_costs_;
};

}  // namespace g2dp
