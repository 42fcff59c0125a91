// Dense cost-volume energy (see grid_energy.h).
#include "guidance/terms/grid_energy.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/near_miss.h"
#include "guidance/energy_registry.h"
#include "occupancy/cost_volume.h"

namespace g2dp {
namespace {

// nu x nv cell-centre points, index a * nv + b (a along u, b along v).
std::vector<Vec2> FootprintLattice(const VehicleParameters& vehicle, double spacing,
                                   double inflation, int* nu_out, int* nv_out) {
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
  *nu_out = nu;
  *nv_out = nv;
  return points;
}

// Bilinear psi at grid coordinates (fx, fy) = ((x - origin) / res - 0.5, ...) of one pose's
// slices, and with kGrad its derivative per cell (gx, gy). kChecked applies CostVolume::Query's
// outside convention (cost 1, zero gradient); without it the caller guarantees
// 0 <= fx < size_x - 1 and 0 <= fy < size_y - 1.
template <bool kChecked, bool kBlend, bool kGrad>
inline double Bilinear(const float* slice0, const float* slice1, double w, int size_x, int size_y,
                       double fx, double fy, double* gx, double* gy) {
  if (kChecked && !(fx >= 0.0 && fx <= size_x - 1 && fy >= 0.0 && fy <= size_y - 1)) {
    if (kGrad) *gx = *gy = 0.0;
    return 1.0;
  }
  int i0 = static_cast<int>(fx);
  int j0 = static_cast<int>(fy);
  if (kChecked) {
    i0 = std::min(i0, size_x - 2);
    j0 = std::min(j0, size_y - 2);
  }
  const double a = fx - i0;
  const double b = fy - j0;
  const size_t offset = static_cast<size_t>(j0) * size_x + i0;
  const float* r0 = slice0 + offset;
  double v00 = r0[0], v10 = r0[1], v01 = r0[size_x], v11 = r0[size_x + 1];
  if (kBlend) {
    const float* r1 = slice1 + offset;
    const double u = 1.0 - w;
    v00 = u * v00 + w * r1[0];
    v10 = u * v10 + w * r1[1];
    v01 = u * v01 + w * r1[size_x];
    v11 = u * v11 + w * r1[size_x + 1];
  }
  if (kGrad) {
    *gx = (1.0 - b) * (v10 - v00) + b * (v11 - v01);
    *gy = (1.0 - a) * (v01 - v00) + a * (v11 - v10);
  }
  return (1.0 - b) * ((1.0 - a) * v00 + a * v10) + b * ((1.0 - a) * v01 + a * v11);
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
  const double resolution = cost_volume_->spec().resolution;
  const double spacing = options.lattice_spacing > 0.0 ? options.lattice_spacing : resolution;
  int nu = 1, nv = 1;
  lattice_ = FootprintLattice(vehicle, spacing, options.inflation, &nu, &nv);
  const int n = static_cast<int>(lattice_.size());
  k_ = aggregation_ == FootprintAggregation::kTopK
           ? std::min(options.k, n)
           : (aggregation_ == FootprintAggregation::kMax ? 1 : n);
  cell_u_.resize(n);
  cell_v_.resize(n);
  for (int i = 0; i < n; ++i) {
    cell_u_[i] = lattice_[i].x() / resolution;
    cell_v_[i] = lattice_[i].y() / resolution;
  }
  corners_[0] = 0;
  corners_[1] = nv - 1;
  corners_[2] = (nu - 1) * nv;
  corners_[3] = n - 1;
  fx_.resize(n);
  fy_.resize(n);
  values_.resize(n);
  group_max_.resize(std::min(n, std::max(k_, 8)));
  chosen_.resize(n);
}

GridEnergy::PoseSlices GridEnergy::SlicesAt(double tau) const {
  const CostVolume& volume = *cost_volume_;
  PoseSlices slices;
  if (tau <= 1.0) {
    slices.slice0 = volume.prepared_slice(1);
  } else if (tau >= volume.num_slices()) {
    slices.slice0 = volume.prepared_slice(volume.num_slices());
  } else {
    const int t0 = static_cast<int>(tau);
    slices.slice0 = volume.prepared_slice(t0);
    slices.w = tau - t0;
    if (slices.w != 0.0) slices.slice1 = volume.prepared_slice(t0 + 1);
  }
  return slices;
}

void GridEnergy::SelectTopK() const {
  const int n = static_cast<int>(values_.size());
  const double* values = values_.data();
  double* group_max = group_max_.data();
  // G >= K strided groups {i : i mod G = g} have G distinct maxima, so the smallest group
  // maximum is <= the K-th largest value and at least K points are >= it. (G >= 8 keeps the
  // running maxima independent for small K.)
  const int groups = static_cast<int>(group_max_.size());
  std::copy(values, values + groups, group_max);
  int base = groups;
  for (; base + groups <= n; base += groups) {
    for (int g = 0; g < groups; ++g) group_max[g] = std::max(group_max[g], values[base + g]);
  }
  for (int g = 0; base + g < n; ++g) group_max[g] = std::max(group_max[g], values[base + g]);
  const double bound = *std::min_element(group_max, group_max + groups);
  int* chosen = chosen_.data();
  int count = 0;
  for (int i = 0; i < n; ++i) {  // branch-free compaction of the candidates
    chosen[count] = i;
    count += values[i] >= bound ? 1 : 0;
  }
  if (count > k_) {
    std::nth_element(chosen, chosen + k_ - 1, chosen + count,
                     [values](int a, int b) { return values[a] > values[b]; });
  }
}

template <bool kChecked, bool kBlend>
double GridEnergy::PoseCostImpl(const PoseSlices& slices, double fx0, double fy0, double c,
                                double s, double* grad_row) const {
  const int n = static_cast<int>(lattice_.size());
  const GridSpec& spec = cost_volume_->spec();
  const int sx = spec.size_x, sy = spec.size_y;
  const float* s0 = slices.slice0;
  const float* s1 = slices.slice1;
  const double w = slices.w;
  double* fx = fx_.data();
  double* fy = fy_.data();
  for (int i = 0; i < n; ++i) {  // p_i in grid cells: (x, y) + R(theta) o_i
    fx[i] = fx0 + (c * cell_u_[i] - s * cell_v_[i]);
    fy[i] = fy0 + (s * cell_u_[i] + c * cell_v_[i]);
  }
  const bool all = k_ == n;
  if (!all || grad_row == nullptr) {
    double* values = values_.data();
    for (int i = 0; i < n; ++i) {
      values[i] =
          Bilinear<kChecked, kBlend, false>(s0, s1, w, sx, sy, fx[i], fy[i], nullptr, nullptr);
    }
    if (!all) SelectTopK();
  }
  const int* chosen = chosen_.data();
  double sum = 0.0, gx = 0.0, gy = 0.0, gh = 0.0;
  for (int j = 0; j < k_; ++j) {
    const int i = all ? j : chosen[j];
    if (grad_row == nullptr) {
      sum += values_[i];
      continue;
    }
    double dx = 0.0, dy = 0.0;  // per cell
    sum += Bilinear<kChecked, kBlend, true>(s0, s1, w, sx, sy, fx[i], fy[i], &dx, &dy);
    const double ru = c * lattice_[i].x() - s * lattice_[i].y();  // R(theta) o_i, metres
    const double rv = s * lattice_[i].x() + c * lattice_[i].y();
    gx += dx;
    gy += dy;
    gh += -dx * rv + dy * ru;  // grad psi . R'(theta) o_i
  }
  const double inv_k = 1.0 / k_;
  if (grad_row != nullptr) {
    const double per_metre = inv_k / spec.resolution;
    grad_row[0] = gx * per_metre;
    grad_row[1] = gy * per_metre;
    grad_row[2] = gh * per_metre;
  }
  return sum * inv_k;
}

double GridEnergy::PoseCost(double tau, const Pose2& pose, double* grad_row) const {
  const GridSpec& spec = cost_volume_->spec();
  const double inv_res = 1.0 / spec.resolution;
  const double c = std::cos(pose.heading);
  const double s = std::sin(pose.heading);
  const double fx0 = (pose.x - spec.origin_x) * inv_res - 0.5;
  const double fy0 = (pose.y - spec.origin_y) * inv_res - 0.5;
  // The lattice is the convex hull of its four corner points, so they bound every point; the
  // margin absorbs rounding between the corner and interior coordinates.
  constexpr double kMargin = 1e-6;
  bool interior = true;
  double lo_x = fx0, hi_x = fx0, lo_y = fy0, hi_y = fy0;
  for (const int i : corners_) {
    const double x = fx0 + (c * cell_u_[i] - s * cell_v_[i]);
    const double y = fy0 + (s * cell_u_[i] + c * cell_v_[i]);
    interior = interior && x >= kMargin && x <= spec.size_x - 1 - kMargin && y >= kMargin &&
               y <= spec.size_y - 1 - kMargin;
    lo_x = std::min(lo_x, x), hi_x = std::max(hi_x, x);
    lo_y = std::min(lo_y, y), hi_y = std::max(hi_y, y);
  }
  // A deferred volume computes the blocks the footprint's bilinear stencils read (a cell of
  // slack on each side for rounding); the corners bound the lattice.
  if (cost_volume_->deferred() && std::isfinite(tau) && hi_x >= -2.0 && lo_x <= spec.size_x + 1 &&
      hi_y >= -2.0 && lo_y <= spec.size_y + 1) {
    const int t0 =
        static_cast<int>(std::clamp(std::floor(tau), 1.0, 1.0 * cost_volume_->num_slices()));
    cost_volume_->Prepare(
        t0, t0 + 1, static_cast<int>(std::floor(lo_x)) - 1, static_cast<int>(std::floor(hi_x)) + 2,
        static_cast<int>(std::floor(lo_y)) - 1, static_cast<int>(std::floor(hi_y)) + 2);
  }
  const PoseSlices slices = SlicesAt(tau);
  const bool blend = slices.slice1 != nullptr;
  if (interior) {
    return blend ? PoseCostImpl<false, true>(slices, fx0, fy0, c, s, grad_row)
                 : PoseCostImpl<false, false>(slices, fx0, fy0, c, s, grad_row);
  }
  return blend ? PoseCostImpl<true, true>(slices, fx0, fy0, c, s, grad_row)
               : PoseCostImpl<true, false>(slices, fx0, fy0, c, s, grad_row);
}

bool GridEnergy::Evaluate(const Trajectory& x, double* value, TrajectoryGradient* grad) const {
  if (grad) grad->setZero(x.size(), 3);
  pose_costs_.assign(x.size(), 0.0);
  const double tau_per_pose = x.dt / cost_volume_->slice_dt();
  if (!std::isfinite(tau_per_pose)) return false;
  // A reframed volume (cost_volume.h): poses move into the data's frame, tau by the offset, and
  // the position gradient rotates back.
  const CostVolume& volume = *cost_volume_;
  const bool reframed = volume.reframed();
  const Pose2& frame = volume.frame();
  const double fc = std::cos(frame.heading), fs = std::sin(frame.heading);
  double total = 0.0;
  for (int k = 1; k < x.size(); ++k) {
    const Pose2& pose = x.poses[k];
    if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.heading)) {
      return false;
    }
    double* row = grad ? grad->row(k).data() : nullptr;
    if (!reframed) {
      pose_costs_[k] = PoseCost(k * tau_per_pose, pose, row);
    } else {
      const Pose2 in_data{frame.x + fc * pose.x - fs * pose.y, frame.y + fs * pose.x + fc * pose.y,
                          pose.heading + frame.heading};
      pose_costs_[k] = PoseCost(k * tau_per_pose + volume.tau_offset(), in_data, row);
      if (row != nullptr) {
        const double gx = row[0], gy = row[1];
        row[0] = fc * gx + fs * gy;
        row[1] = -fs * gx + fc * gy;
      }
    }
    total += pose_costs_[k];
  }
  *value = total;
  return std::isfinite(total);
}

G2DP_ENERGY_TERM_FILE(grid_energy) {
  RegisterEnergyTerm<GridEnergy>(registry, "grid",
                                 "dense cost-volume energy: footprint top-K / mean / max per step");
}

}  // namespace g2dp
