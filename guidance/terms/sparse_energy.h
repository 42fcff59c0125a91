// Diffusion Planner's instance-level collision energy (reference_planners.md 2.6, the repo's
// model/guidance/collision.py), the paper's "Sparse" guidance baseline, against neighbour futures
// that are the log (`oracle`) or constant-velocity predictions (`predicted`).
//
// For every future pose k = 1..N and every neighbour j valid at tau = k:
//   ego box    B_k: centre p_k + center_offset (cos, sin)(theta_k), vehicle length / width
//              + inflation (heading held fixed: it carries no gradient);
//   other box  N_jk: the neighbour's box at tau = k, length / width + inflation;
//   d_jk = SAT signed distance (below);  c_jk = max(1 - d_jk / clip_distance, 0).
// With A = {c > 1} (penetration) and B = {0 < c <= 1} (within clip_distance):
//   e(x) = exp( sum_A c / (|A| + 1e-5) + sum_B c / (|B| + 1e-5) )           (= -r of the repo)
//   g_k  = d e / d p_k                          (pose 0: 0)
//   l_k  = g_k . n_k,  n_k = (-sin, cos)(theta_k)            lateral part; longitudinal part * 0
//   s_k  = sum_{j=0..20} w_j l_{clamp(k + j - 10, 0, N)},  w_j = exp(-(-2 + 0.2 j)^2 / 4)
//   G_k  = energy_scale * s_k n_k
//   E(x) = sum_{k=0..N} G_k . p_k  with G held fixed (stop-gradient),   dE/dp_k = G_k.
// Descending E moves the ego sideways, away from the boxes, like the repo's ascent on its reward
// 3 sum <stopgrad(g~), p> with r = -e. The gradient is a designed surrogate (see
// surrogate_energy.h): the checker verifies Linearised(x), and CollisionCost's gradient g is
// checked against finite differences on its own.
//
// SAT distance (`distance`): with the 8 projection gaps of the two boxes on the 4 edge normals,
//   diffusion_planner: all gaps < 0 (overlap): max gap; otherwise: min of the gaps >= 0 (the
//                      repo's batch_signed_distance_rect);
//   max_axis:          max gap, i.e. core SignedDistance (differs from the repo only when two or
//                      more axes separate the boxes).
// The mean is over the pairs of one trajectory (the repo pools them over its batch; with one
// sample per plan they agree).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/agent.h"
#include "core/energy.h"
#include "guidance/energy_context.h"
#include "guidance/surrogate_energy.h"

namespace g2dp {

// A box prepared for the separating-axis test: centre, unit axes and half sizes.
struct SatBox {
  Vec2 center = Vec2::Zero();
  Vec2 forward = Vec2::UnitX();
  Vec2 left = Vec2::UnitY();
  double half_length = 0.0;
  double half_width = 0.0;
  static SatBox From(const OrientedBox& box);
};

// SAT distance between two boxes and, when d_dcenter_a is not null, its derivative with respect
// to a's centre (headings and sizes fixed). `max_axis` selects core SignedDistance's convention.
double SatDistance(const SatBox& a, const SatBox& b, bool max_axis, Vec2* d_dcenter_a);
double SatDistance(const OrientedBox& a, const OrientedBox& b, bool max_axis, Vec2* d_dcenter_a);

class SparseCollisionEnergy : public EnergyTerm, public SurrogateGradientTerm {
 public:
  struct Options {
    std::string neighbours = "predicted";  // oracle | predicted
    std::string distance = "diffusion_planner";
    double inflation = 1.0;       // m added to every box's length and to its width
    double clip_distance = 1.0;   // m
    double center_offset = 1.67;  // m, rear axle -> box centre (the repo's COG_TO_REAR)
    double energy_scale = 3.0;
    bool lateral_only = true;  // zero the longitudinal part of g (the repo's "* 0")
    bool smooth = true;        // 21-tap Gaussian along time on the lateral part

    template <typename V>
    void Visit(V& v) {
      v("neighbours", neighbours, "neighbour futures: oracle (the log) | predicted (const. vel.)");
      v("distance", distance, "SAT convention: diffusion_planner | max_axis");
      v("inflation", inflation, "m added to each box's length and width");
      v("clip_distance", clip_distance, "m, distance at which the clipped cost reaches 0");
      v("center_offset", center_offset, "m from the rear axle forward to the ego box centre");
      v("energy_scale", energy_scale, "factor on the surrogate gradient (the repo's 3.0)");
      v("lateral_only", lateral_only, "drop the longitudinal component of the gradient");
      v("smooth", smooth, "smooth the lateral component along time (21-tap Gaussian)");
    }
    bool IsValid(std::string* error) const;
  };

  // Throws std::invalid_argument on invalid options or when the chosen futures are missing.
  SparseCollisionEnergy(const EnergyContext& context, const Options& options);
  // The futures `neighbours` names.
  static ContextNeeds Needs(const Options& options) {
    ContextNeeds needs;
    (options.neighbours == "oracle" ? needs.oracle_futures : needs.predicted_futures) = true;
    return needs;
  }

  std::string_view name() const override { return "sparse"; }
  bool Evaluate(const Trajectory& x, double* value, TrajectoryGradient* grad) const override;
  std::unique_ptr<EnergyTerm> Linearised(const Trajectory& x) const override;

  // e(x) above and, when raw_grad is not null, its true gradient g (x, y columns; heading 0).
  double CollisionCost(const Trajectory& x, TrajectoryGradient* raw_grad) const;
  int num_neighbours() const { return static_cast<int>(futures_->size()); }

 private:
  struct Pair {
    int pose;
    double c;
    Vec2 dc_dp;
  };
  // Surrogate gradient G from the raw gradient g (projection + smoothing + scale).
  void Surrogate(const Trajectory& x, const TrajectoryGradient& raw, TrajectoryGradient* out) const;

  std::shared_ptr<const std::vector<NeighbourFuture>> futures_;
  std::vector<std::vector<SatBox>> boxes_;  // inflated neighbour boxes valid at each step tau
  double futures_dt_;
  double ego_length_, ego_width_;
  Options options_;
  bool max_axis_;
  mutable std::vector<Pair> pairs_;
  mutable std::vector<double> lateral_;
  mutable TrajectoryGradient raw_, surrogate_;
};

}  // namespace g2dp
