// Kinematic energy terms from finite differences of the poses, usable in guidance and refiners.
#pragma once

#include <string>
#include <string_view>

#include "core/energy.h"
#include "guidance/energy_context.h"

namespace g2dp {

// Hinge on speed over the limit:
//   E(x) = sum_{k=1..N} max(v_k - (v_lim + margin), 0)^2,
//   v_k = ((p_{k+1} - p_{k-1}) / (2 dt)) . (cos, sin)(theta_k)   (Trajectory::Speeds; one-sided
//   (p_N - p_{N-1}) / dt at the last pose).
// v_lim is `limit` when > 0, else the context's speed limit; with neither known E = 0.
class SpeedLimitEnergy : public EnergyTerm {
 public:
  struct Options {
    double limit = 0.0;   // m/s; 0 = the context's (map) speed limit
    double margin = 0.0;  // m/s tolerated above the limit

    template <typename V>
    void Visit(V& v) {
      v("limit", limit, "m/s speed limit, 0 = the lane's limit from the context");
      v("margin", margin, "m/s above the limit that is not penalised");
    }
    bool IsValid(std::string* error) const;
  };

  SpeedLimitEnergy(const EnergyContext& context, const Options& options);
  // The map's speed limit unless `limit` is set.
  static ContextNeeds Needs(const Options& options) {
    ContextNeeds needs;
    needs.map = !(options.limit > 0.0);
    return needs;
  }
  std::string_view name() const override { return "speed_limit"; }
  bool Evaluate(const Trajectory& x, double* value, TrajectoryGradient* grad) const override;
  double limit() const { return limit_; }

 private:
  double limit_;  // effective threshold v_lim + margin; <= 0 means none
};

// Acceleration and jerk of the positions, as integrals of their squares:
//   a_k = (p_{k+1} - 2 p_k + p_{k-1}) / dt^2,                k = 1..N-1
//   j_k = (p_{k+2} - 3 p_{k+1} + 3 p_k - p_{k-1}) / dt^3,    k = 1..N-2
//   E(x) = dt (w_a sum_k |a_k|^2 + w_j sum_k |j_k|^2).
// Pose 0 (the current state) enters the differences, so its gradient row is not zero.
class ComfortEnergy : public EnergyTerm {
 public:
  struct Options {
    double acceleration_weight = 1.0;
    double jerk_weight = 0.1;

    template <typename V>
    void Visit(V& v) {
      v("acceleration_weight", acceleration_weight, "weight w_a on squared acceleration");
      v("jerk_weight", jerk_weight, "weight w_j on squared jerk");
    }
    bool IsValid(std::string* error) const;
  };

  explicit ComfortEnergy(const Options& options);
  ComfortEnergy(const EnergyContext&, const Options& options) : ComfortEnergy(options) {}
  static ContextNeeds Needs(const Options&) { return {}; }
  std::string_view name() const override { return "comfort"; }
  bool Evaluate(const Trajectory& x, double* value, TrajectoryGradient* grad) const override;

 private:
  Options options_;
};

}  // namespace g2dp
