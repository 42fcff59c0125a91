// Diffusion Planner's collision energy (see sparse_energy.h).
#include "guidance/terms/sparse_energy.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "guidance/energy_registry.h"

namespace g2dp {
namespace {

constexpr int kTaps = 21;
constexpr int kHalfTaps = 10;
constexpr double kCountEpsilon = 1e-5;

const std::array<double, kTaps>& GaussianTaps() {
  static const std::array<double, kTaps> taps = [] {
    std::array<double, kTaps> w{};
    for (int j = 0; j < kTaps; ++j) {
      const double s = -2.0 + 4.0 * j / (kTaps - 1);
      w[j] = std::exp(-s * s / 4.0);
    }
    return w;
  }();
  return taps;
}

// Half extent of a box with unit axes (f, l) and half sizes (hl, hw) projected on the unit n.
double HalfExtent(const SatBox& box, const Vec2& n) {
  return box.half_length * std::abs(box.forward.dot(n)) +
         box.half_width * std::abs(box.left.dot(n));
}

}  // namespace

SatBox SatBox::From(const OrientedBox& box) {
  SatBox out;
  out.center = box.center;
  out.forward = box.Forward();
  out.left = box.Left();
  out.half_length = 0.5 * box.length;
  out.half_width = 0.5 * box.width;
  return out;
}

double SatDistance(const SatBox& a, const SatBox& b, bool max_axis, Vec2* d_dcenter_a) {
  const std::array<Vec2, 4> axes = {a.forward, a.left, b.forward, b.left};
  double best_max = -1e300, best_min_positive = 1e300;
  Vec2 grad_max = Vec2::Zero(), grad_min_positive = Vec2::Zero();
  bool any_non_negative = false;
  for (const Vec2& n : axes) {
    const double pa = a.center.dot(n), pb = b.center.dot(n);
    const double ra = HalfExtent(a, n), rb = HalfExtent(b, n);
    // proj_a_min - proj_b_max (d/dc_a = +n) and proj_b_min - proj_a_max (d/dc_a = -n).
    const std::array<double, 2> gaps = {(pa - ra) - (pb + rb), (pb - rb) - (pa + ra)};
    for (int side = 0; side < 2; ++side) {
      const double gap = gaps[side];
      const Vec2 grad = side == 0 ? n : Vec2(-n);
      if (gap > best_max) {
        best_max = gap;
        grad_max = grad;
      }
      if (gap >= 0.0) {
        any_non_negative = true;
        if (gap < best_min_positive) {
          best_min_positive = gap;
          grad_min_positive = grad;
        }
      }
    }
  }
  const bool use_max = max_axis || !any_non_negative;
  if (d_dcenter_a != nullptr) *d_dcenter_a = use_max ? grad_max : grad_min_positive;
  return use_max ? best_max : best_min_positive;
}

double SatDistance(const OrientedBox& a, const OrientedBox& b, bool max_axis, Vec2* d_dcenter_a) {
  return SatDistance(SatBox::From(a), SatBox::From(b), max_axis, d_dcenter_a);
}

bool SparseCollisionEnergy::Options::IsValid(std::string* error) const {
  if (neighbours != "oracle" && neighbours != "predicted") {
    *error = "neighbours must be oracle or predicted, got '" + neighbours + "'";
    return false;
  }
  if (distance != "diffusion_planner" && distance != "max_axis") {
    *error = "distance must be diffusion_planner or max_axis, got '" + distance + "'";
    return false;
  }
  if (!(inflation >= 0.0) || !(clip_distance > 0.0) || !std::isfinite(center_offset) ||
      !std::isfinite(energy_scale)) {
    *error = "need inflation >= 0, clip_distance > 0 and finite center_offset, energy_scale";
    return false;
  }
  return true;
}

SparseCollisionEnergy::SparseCollisionEnergy(const EnergyContext& context, const Options& options)
    : futures_dt_(context.dt),
      ego_length_(context.vehicle.length() + options.inflation),
      ego_width_(context.vehicle.width + options.inflation),
      options_(options),
      max_axis_(options.distance == "max_axis") {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("sparse energy: " + error);
  futures_ = options.neighbours == "oracle" ? context.oracle_futures : context.predicted_futures;
  if (!futures_) {
    throw std::invalid_argument("sparse energy: the context has no " + options.neighbours +
                                " neighbour futures");
  }
  // Inflated neighbour boxes with their axes, per future step (invalid steps stay empty).
  for (const NeighbourFuture& future : *futures_) {
    for (int tau = 0; tau < static_cast<int>(future.boxes.size()); ++tau) {
      if (tau >= static_cast<int>(boxes_.size())) boxes_.emplace_back();
      if (!future.valid[tau]) continue;
      OrientedBox inflated = future.boxes[tau];
      inflated.length += options.inflation;
      inflated.width += options.inflation;
      boxes_[tau].push_back(SatBox::From(inflated));
    }
  }
}

double SparseCollisionEnergy::CollisionCost(const Trajectory& x,
                                            TrajectoryGradient* raw_grad) const {
  pairs_.clear();
  double sum_a = 0.0, sum_b = 0.0;
  int count_a = 0, count_b = 0;
  const double frames_per_pose = x.dt / futures_dt_;
  for (int k = 1; k < x.size(); ++k) {
    const Pose2& pose = x.poses[k];
    const int tau = static_cast<int>(std::lround(k * frames_per_pose));
    if (tau >= static_cast<int>(boxes_.size()) || boxes_[tau].empty()) continue;
    SatBox ego;
    ego.forward = Vec2(std::cos(pose.heading), std::sin(pose.heading));
    ego.left = Vec2(-ego.forward.y(), ego.forward.x());
    ego.center = pose.position() + options_.center_offset * ego.forward;
    ego.half_length = 0.5 * ego_length_;
    ego.half_width = 0.5 * ego_width_;
    for (const SatBox& other : boxes_[tau]) {
      Vec2 dd_dc;
      const double d = SatDistance(ego, other, max_axis_, &dd_dc);
      const double c = 1.0 - d / options_.clip_distance;
      if (!(c > 0.0)) continue;
      pairs_.push_back(Pair{k, c, -dd_dc / options_.clip_distance});
      if (c > 1.0) {
        sum_a += c;
        ++count_a;
      } else {
        sum_b += c;
        ++count_b;
      }
    }
  }
  const double inv_a = 1.0 / (count_a + kCountEpsilon);
  const double inv_b = 1.0 / (count_b + kCountEpsilon);
  const double e = std::exp(sum_a * inv_a + sum_b * inv_b);
  if (raw_grad != nullptr) {
    raw_grad->setZero(x.size(), 3);
    for (const Pair& pair : pairs_) {
      const double w = e * (pair.c > 1.0 ? inv_a : inv_b);
      raw_grad->row(pair.pose).head<2>() += w * pair.dc_dp.transpose();
    }
  }
  return e;
}

void SparseCollisionEnergy::Surrogate(const Trajectory& x, const TrajectoryGradient& raw,
                                      TrajectoryGradient* out) const {
  const int n = x.size();
  lateral_.resize(n);
  for (int k = 0; k < n; ++k) {
    const double h = x.poses[k].heading;
    lateral_[k] = -std::sin(h) * raw(k, 0) + std::cos(h) * raw(k, 1);
  }
  const std::array<double, kTaps>& taps = GaussianTaps();
  out->setZero(n, 3);
  for (int k = 0; k < n; ++k) {
    double smoothed = lateral_[k];
    if (options_.smooth) {
      smoothed = 0.0;
      for (int j = 0; j < kTaps; ++j) {
        smoothed += taps[j] * lateral_[std::clamp(k + j - kHalfTaps, 0, n - 1)];
      }
    }
    const double c = std::cos(x.poses[k].heading), s = std::sin(x.poses[k].heading);
    const double longitudinal = options_.lateral_only ? 0.0 : c * raw(k, 0) + s * raw(k, 1);
    (*out)(k, 0) = options_.energy_scale * (c * longitudinal - s * smoothed);
    (*out)(k, 1) = options_.energy_scale * (s * longitudinal + c * smoothed);
  }
}

bool SparseCollisionEnergy::Evaluate(const Trajectory& x, double* value,
                                     TrajectoryGradient* grad) const {
  for (const Pose2& p : x.poses) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.heading)) return false;
  }
  CollisionCost(x, &raw_);
  TrajectoryGradient* surrogate = grad != nullptr ? grad : &surrogate_;
  Surrogate(x, raw_, surrogate);
  double total = 0.0;
  for (int k = 0; k < x.size(); ++k) {
    total += (*surrogate)(k, 0) * x.poses[k].x + (*surrogate)(k, 1) * x.poses[k].y;
  }
  *value = total;
  return std::isfinite(total) && surrogate->allFinite();
}

std::unique_ptr<EnergyTerm> SparseCollisionEnergy::Linearised(const Trajectory& x) const {
  double value = 0.0;
  TrajectoryGradient slope;
  if (!Evaluate(x, &value, &slope)) return nullptr;
  return std::make_unique<LinearEnergy>("sparse_linearised", slope, 0.0);
}

G2DP_ENERGY_TERM_FILE(sparse_energy) {
  RegisterEnergyTerm<SparseCollisionEnergy>(
      registry, "sparse",
      "Diffusion Planner's instance collision energy vs oracle / predicted neighbours");
}

}  // namespace g2dp
