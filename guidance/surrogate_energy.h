// Energies whose gradient is a designed surrogate rather than dE/dx, and the linear energy that
// the gradient checker verifies in their place.
//
// Diffusion Planner's collision energy is E(x) = <stopgrad(G(x)), x>: its value is linear in x
// with G frozen, and its reported gradient is G(x), not d/dx <G(x), x>. A finite-difference check
// of E itself would differentiate through G and fail by design. Such a term implements
// SurrogateGradientTerm; the checker then verifies Linearised(x), the energy with G frozen at x,
// E_x(y) = <G(x), y> + b, whose value and gradient at y = x equal the term's. The maths inside G
// gets its own finite-difference test (see SparseCollisionEnergy::CollisionCost).
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "core/energy.h"

namespace g2dp {

// E(y) = offset + sum_k G_k . (y_k.x, y_k.y, y_k.heading); dE/dy = G. Evaluate returns false when
// y has a different pose count than G.
class LinearEnergy : public EnergyTerm {
 public:
  LinearEnergy(std::string name, TrajectoryGradient slope, double offset = 0.0);
  std::string_view name() const override { return name_; }
  bool Evaluate(const Trajectory& x, double* value, TrajectoryGradient* grad) const override;

 private:
  std::string name_;
  TrajectoryGradient slope_;
  double offset_;
};

class SurrogateGradientTerm {
 public:
  virtual ~SurrogateGradientTerm() = default;
  // The term with its surrogate gradient frozen at x; null when Evaluate fails at x.
  virtual std::unique_ptr<EnergyTerm> Linearised(const Trajectory& x) const = 0;
};

}  // namespace g2dp
