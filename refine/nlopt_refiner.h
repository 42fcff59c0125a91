// The `nlopt` refiner: the same trajectory NLP as `ipopt` (refine/trajectory_nlp.h) through NLopt,
// for a solver comparison on one problem (objective reached, constraint violation, time).
//
// NLopt sees the condensed (single-shooting) form of the NLP: the controls u are the variables,
// the states follow from rolling the dynamics out (the dynamics rows hold exactly), and every other
// ranged row lo <= c <= hi and the speed bounds become inequalities c - hi <= 0, lo - c <= 0 with
// gradients J_u + J_s S, S = ds/du (TrajectoryNlp::StateSensitivity). Same optimum, 60 variables
// instead of 184 on a 31-pose horizon.
// algorithm = slsqp:  NLopt's LD_SLSQP with those inequalities (dense Jacobians).
// algorithm = lbfgs_penalty:  LD_LBFGS with box bounds on u on the quadratic penalty form
//   P(u) = J(u) + rho / 2 sum_i max(0, c_i(u))^2,
//   rho = rho_0 growth^i over `penalty_rounds` rounds, each warm-started from the last.
// The NLopt C API is used, so nothing throws; NLopt stays out of this header.
#pragma once

#include <string>

#include "refine/nlp_refine.h"
#include "refine/refiner.h"
#include "refine/trajectory_nlp.h"

namespace g2dp {

struct NloptRefinerOptions {
  TrajectoryNlpOptions nlp;
  std::string algorithm = "slsqp";    // slsqp | lbfgs_penalty
  int max_eval = 300;                 // objective evaluations (all rounds together)
  double max_time_ms = 50.0;          // time budget per call on budget_clock
  std::string budget_clock = "none";  // none | wall | thread_cpu (nlp_refine.h BudgetClock)
  // 1e-4 (was 1e-7): SLSQP stops after fewer evaluations at an objective close to the optimum
  // (refine_bench's obstacle: docs/refinement.md, "nlopt, scaled controls").
  double ftol_rel = 1e-4;
  double xtol_rel = 1e-4;
  // Absolute objective tolerance: a sample with nothing to fix starts at J ~ 0, where a relative
  // tolerance never triggers and SLSQP ran to its evaluation budget (docs/refinement.md, "nlopt,
  // scaled controls").
  double ftol_abs = 1e-9;
  // NLopt's variables are the controls scaled to unit objective curvature (nlopt_refiner.cc
  // CondensedProblem::ScaleByCurvature); false: the controls themselves.
  bool scale_controls = true;
  double penalty_initial = 100.0;
  double penalty_growth = 10.0;
  int penalty_rounds = 4;

  template <typename V>
  void Visit(V& v) {
    v("nlp", nlp, "the trajectory NLP");
    v("algorithm", algorithm, "slsqp | lbfgs_penalty");
    v("max_eval", max_eval, "objective-evaluation budget");
    v("max_time_ms", max_time_ms, "time budget per call (ms) on budget_clock");
    v("budget_clock", budget_clock,
      "none (max_eval alone) | wall | thread_cpu: clock of max_time_ms");
    v("ftol_rel", ftol_rel, "relative objective tolerance");
    v("xtol_rel", xtol_rel, "relative step tolerance");
    v("ftol_abs", ftol_abs, "absolute objective tolerance");
    v("scale_controls", scale_controls, "scale the controls to unit objective curvature");
    v("penalty_initial", penalty_initial, "rho_0 of lbfgs_penalty");
    v("penalty_growth", penalty_growth, "rho factor per round");
    v("penalty_rounds", penalty_rounds, "rounds of lbfgs_penalty");
  }
  bool IsValid(std::string* error) const;
};

class NloptRefiner : public Refiner {
 public:
  // Throws std::invalid_argument when the options are invalid.
  explicit NloptRefiner(const NloptRefinerOptions& options);
  std::string_view name() const override { return "nlopt"; }
  RefineResult Refine(const RefineRequest& request) override;
  const NloptRefinerOptions& options() const { return options_; }

 private:
  // One NLopt solve of `nlp` (condensed form) from its warm start, stopped when `budget` expires.
  NlpSolveOutcome Solve(TrajectoryNlp* nlp, const RefineBudget& budget) const;

  NloptRefinerOptions options_;
};

}  // namespace g2dp
