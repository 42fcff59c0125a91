// Guidance strategies: SamplerHook implementations built from config, registered by name. A
// strategy's options are parsed once, when a planner is built, into a GuidanceBuilder; per
// planning call the builder makes the call's hook from the call's EnergyContext (no YAML read).
//
//   none          never active (unguided sampling; "unguided is a strategy, not a missing one")
//   weighted_sum  E = sum_i w_i E_i over a term list, lambda = `scale` inside `window`
//
// Window convention. `window: [first, last]` lists, inclusively, the values of SamplerStep::step
// at which x0_hat is corrected. SamplerStep::step is 0-based: the network evaluation at t_k of
// the solver's time grid t_0 = 1 > ... > t_N = t_end has step k, k = 0..N-1, and the final
// denoise-to-zero evaluation has step N. The paper's "steps 8-9 of 10" count evaluations from 1,
// so they are steps 7 and 8 here, the default window [7, 8]: with N = 10 these are t = 0.0536 and
// 0.0181, exactly the evaluations that Diffusion Planner's guidance window 0.005 < t < 0.1
// selects (reference_planners.md 2.6). `window: [8, 9]` would guide t = 0.0181 and 0.0050.
//
// The hook evaluates the energy of each sample in metres: from the normalised rows
// (x~, y~, c, s), x = 20 x~ + 10, y = 20 y~, theta = atan2(s, c) (NormalisedState), and maps the
// gradient back by the chain rule:
//   dE/dx~ = 20 dE/dx,  dE/dy~ = 20 dE/dy,
//   dE/dc = -s / (c^2 + s^2) dE/dtheta,  dE/ds = c / (c^2 + s^2) dE/dtheta;
// pose 0 rows are zero (the current state is pinned).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/config.h"
#include "core/energy.h"
#include "core/registry.h"
#include "guidance/energy_context.h"
#include "guidance/energy_registry.h"
#include "guidance/sampler_hook.h"

namespace g2dp {

struct GuidanceOptions {
  std::string strategy = "none";
  double scale = 0.5;                // lambda_t, constant inside the window
  std::vector<int> window = {7, 8};  // [first, last] SamplerStep::step, inclusive (see above)
  std::string injection = "x0_straight_through";
  int inner_steps = 1;
  double max_shift_m = 0.0;  // cap of one correction's largest position shift (0: none)
  double step_m = 0.0;       // normalised step: each correction's largest shift exactly (0: off)
  YAML::Node terms;          // list of {name, weight, options} (energy_registry.h)

  template <typename V>
  void Visit(V& v) {
    v("strategy", strategy, "guidance strategy: none | weighted_sum");
    v("scale", scale, "guidance scale lambda (0 = unguided, bit for bit)");
    v("window", window,
      "[first, last] 0-based solver steps guided (SamplerStep::step; the paper's steps 8-9 of 10 "
      "are [7, 8]; N = denoise-to-zero)");
    v("injection", injection, "x0_straight_through | backprop");
    v("inner_steps", inner_steps, "gradient corrections per guided step");
    v("max_shift_m", max_shift_m,
      "m, largest position shift one correction may make to a sample (0: no cap)");
    v("step_m", step_m,
      "m, normalised step: every correction moves a sample's most-shifted pose by exactly this "
      "(the gradient direction, lambda unused; 0: the lambda sigma^2 / alpha step)");
    v("terms", terms, "energy terms: list of {name, weight, options}");
  }
  bool IsValid(std::string* error) const;
};

// (x~, y~, c, s) rows of one sample (P poses) -> poses in metres, dt between poses.
void NormalisedToTrajectory(const double* rows, int num_poses, double dt, Trajectory* out);
// dE/d(x, y, theta) -> dE/d(x~, y~, c, s) at the rows `rows` (chain rule above); pose 0 -> 0.
// Returns false when a (c, s) pair is zero and the gradient is not finite.
bool GradientToNormalised(const double* rows, const TrajectoryGradient& grad, int num_poses,
                          double* out);

class NullGuidance : public SamplerHook {
 public:
  std::string_view name() const override { return "none"; }
  bool ActiveAt(const SamplerStep&) const override { return false; }
  double Scale(const SamplerStep&) const override { return 0.0; }
  InjectionForm injection() const override { return InjectionForm::kX0StraightThrough; }
  int inner_steps() const override { return 1; }
  // Zero gradient, zero energies.
  bool EnergyGradient(const SamplerStep& step, const double* x0_hat, double* grad,
                      double* energies) override;
};

// Classifier-style guidance by one energy (usually a WeightedSum) at the x0 prediction.
class EnergyGuidance : public SamplerHook {
 public:
  EnergyGuidance(std::unique_ptr<EnergyTerm> energy, const GuidanceOptions& options, double dt);

  std::string_view name() const override { return "weighted_sum"; }
  // scale > 0, at least one term, and window[0] <= step.step <= window[1].
  bool ActiveAt(const SamplerStep& step) const override;
  double Scale(const SamplerStep&) const override { return scale_; }
  InjectionForm injection() const override { return injection_; }
  int inner_steps() const override { return inner_steps_; }
  double max_shift_m() const override { return max_shift_m_; }
  double step_m() const override { return step_m_; }
  bool EnergyGradient(const SamplerStep& step, const double* x0_hat, double* grad,
                      double* energies) override;

  const EnergyTerm& energy() const { return *energy_; }

 private:
  std::unique_ptr<EnergyTerm> energy_;
  double scale_;
  int first_, last_;
  bool has_terms_ = true;
  InjectionForm injection_;
  int inner_steps_;
  double max_shift_m_;
  double step_m_;
  double dt_;
  Trajectory trajectory_;        // scratch, one sample in metres
  TrajectoryGradient gradient_;  // scratch
};

// One configured strategy: options parsed and validated once; builds the hook of one call.
class GuidanceBuilder {
 public:
  virtual ~GuidanceBuilder() = default;
  // What the strategy's terms read from the context.
  virtual ContextNeeds needs() const = 0;
  // The hook for one planning call (trajectory dt = context.dt).
  virtual std::unique_ptr<SamplerHook> Build(const EnergyContext& context) const = 0;
};

// name -> GuidanceBuilder from the guidance node (GuidanceOptions) and the term registry.
using GuidanceRegistry = Registry<GuidanceBuilder, const ConfigNode&, const EnergyRegistry&>;

// `none` and `weighted_sum`.
void RegisterBuiltinStrategies(GuidanceRegistry& registry);

// The builder the node's `strategy` (default none) names, its options and terms parsed; throws
// ConfigError naming the field (unknown strategy, unknown term, bad options).
std::unique_ptr<GuidanceBuilder> ReadGuidance(const ConfigNode& node,
                                              const GuidanceRegistry& strategies,
                                              const EnergyRegistry& energies);

}  // namespace g2dp
