// The one energy interface shared by guidance (inside the denoising loop) and refinement (inside
// the optimiser's objective), its weighted composition, and the finite-difference checker.
//
// Frames: an energy is evaluated on a trajectory in the ego frame of the planning call (the frame
// of the cost volume); gradients are in metres and radians with respect to each pose's
// (x, y, heading).
//
// Usage:
//   WeightedSum energy;
//   energy.Add(std::make_unique<GridEnergy>(...), 1.0);
//   double e; TrajectoryGradient g;
//   if (!energy.Evaluate(traj, &e, &g)) { /* non-finite */ }
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/trajectory.h"

namespace g2dp {

class EnergyTerm {
 public:
  virtual ~EnergyTerm() = default;
  virtual std::string_view name() const = 0;
  // Value of E(x); when grad != nullptr also dE/dx (resized to x.size() x 3 and overwritten).
  // Returns false on non-finite input or output.
  virtual bool Evaluate(const Trajectory& x, double* value, TrajectoryGradient* grad) const = 0;
};

// E(x) = sum_i w_i E_i(x). Evaluate() also records each term's last value for reporting, so one
// WeightedSum must not be evaluated from several threads at once (give each worker its own).
class WeightedSum : public EnergyTerm {
 public:
  struct Entry {
    std::unique_ptr<EnergyTerm> term;
    double weight = 1.0;
  };

  std::string_view name() const override { return "weighted_sum"; }
  void Add(std::unique_ptr<EnergyTerm> term, double weight);
  bool Evaluate(const Trajectory& x, double* value, TrajectoryGradient* grad) const override;

  const std::vector<Entry>& terms() const { return terms_; }
  bool empty() const { return terms_.empty(); }
  // Unweighted value of each term at the last Evaluate call, in Add order.
  const std::vector<double>& last_values() const { return last_values_; }
  // "name=value*weight ..." for the last evaluation.
  std::string Breakdown() const;

 private:
  std::vector<Entry> terms_;
  mutable std::vector<double> last_values_;
  mutable TrajectoryGradient scratch_;  // one term's gradient, reused across calls
};

// Result of comparing an energy's analytic gradient with central finite differences.
struct GradientCheckResult {
  bool ok = false;
  double max_abs_error = 0.0;
  double max_rel_error = 0.0;
  int worst_pose = -1;
  int worst_component = -1;  // 0 x, 1 y, 2 heading
  std::string message;       // explains a failure
};

// Central differences with step h on every pose component; an entry passes when
// |g_fd - g| <= abs_tol + rel_tol * max(|g_fd|, |g|). Poses in `fixed_poses` (e.g. pose 0) are
// skipped. Analytic entries that the term leaves untouched show up as errors: the buffer is
// pre-filled with a sentinel.
GradientCheckResult CheckEnergyGradient(const EnergyTerm& term, const Trajectory& x,
                                        double h = 1e-5, double abs_tol = 1e-5,
                                        double rel_tol = 1e-3,
                                        const std::vector<int>& fixed_poses = {});

}  // namespace g2dp
