// The `ipopt` refiner: the trajectory NLP (refine/trajectory_nlp.h) solved by Ipopt's interior
// point method with exact first derivatives and either the analytic Lagrangian Hessian (exact for
// everything except the energy terms, which provide first derivatives only and add no curvature)
// or a limited-memory (L-BFGS) approximation, warm-started from the sample. Ipopt stays behind a
// pointer to implementation: this header does not include it.
//
// Budget: max_iter iterations, and max_time_ms on `budget_clock` when that is wall or thread_cpu
// (polled in the iteration callback; refine/nlp_refine.h RefineBudget). The default `none` leaves
// the iteration count alone, so a result does not depend on the machine. A budget hit returns the
// best feasible iterate; no feasible point returns the input with kFailed. `derivative_test =
// first-order` runs Ipopt's derivative checker at the warm start; the number of errors it reports
// lands in the summary.
#pragma once

#include <memory>
#include <string>

#include "refine/refiner.h"
#include "refine/trajectory_nlp.h"

namespace g2dp {

struct IpoptRefinerOptions {
  TrajectoryNlpOptions nlp;
  int max_iter = 100;
  double max_time_ms = 50.0;
  std::string budget_clock = "none";  // none | wall | thread_cpu (nlp_refine.h BudgetClock)
  double tol = 1e-4;                  // Ipopt's tol (scaled NLP error)
  double acceptable_tol = 1e-2;       // Ipopt's acceptable_tol
  std::string hessian = "analytic";   // analytic | limited-memory
  int limited_memory_history = 6;     // L-BFGS pairs
  std::string mu_strategy = "monotone";
  double mu_init = 1e-2;  // small: the warm start is usually close to the solution
  // Ipopt's bound_push and bound_frac. 0.1 rather than "as close to the warm start as possible":
  // a sample through an obstacle starts infeasible in its clearance rows, and slacks started at
  // the bounds made the first iterations crawl at tiny step sizes (refine_bench's iteration
  // counts: docs/refinement.md, "ipopt, 8263a57").
  double bound_push = 0.1;
  std::string linear_solver = "mumps";
  // MUMPS workspace over its estimate, in percent (Ipopt's default 1000). Small: our KKT systems
  // are small and a 10x workspace is allocated and page-faulted on every factorization
  // (docs/refinement.md, "MUMPS workspace"); Ipopt grows it by itself when MUMPS asks for more.
  int mumps_mem_percent = 5;
  // Per-factorization overhead dominates on these small KKT systems (~1000 rows, ~2000
  // non-zeros): no scaling (instead of MUMPS' automatic choice), AMD ordering, and no iterative
  // refinement step unless the residual asks for one (what they save: docs/refinement.md,
  // "ipopt, 8263a57").
  int mumps_scaling = 0;                 // Ipopt's mumps_scaling (77: MUMPS chooses)
  int mumps_pivot_order = 0;             // Ipopt's mumps_pivot_order (0: AMD, 7: MUMPS chooses)
  int min_refinement_steps = 0;          // Ipopt's min_refinement_steps (its default 1)
  std::string derivative_test = "none";  // none | first-order
  double derivative_test_tol = 1e-4;
  double derivative_test_perturbation = 1e-7;
  int print_level = 0;

  template <typename V>
  void Visit(V& v) {
    v("nlp", nlp, "the trajectory NLP");
    v("max_iter", max_iter, "Ipopt iteration budget");
    v("max_time_ms", max_time_ms, "time budget per call (ms) on budget_clock");
    v("budget_clock", budget_clock,
      "none (max_iter alone) | wall | thread_cpu: clock of max_time_ms");
    v("tol", tol, "Ipopt convergence tolerance");
    v("acceptable_tol", acceptable_tol, "Ipopt acceptable tolerance");
    v("hessian", hessian,
      "analytic (exact except the energy terms' curvature) | limited-memory (L-BFGS)");
    v("limited_memory_history", limited_memory_history, "L-BFGS history length");
    v("mu_strategy", mu_strategy, "adaptive | monotone");
    v("mu_init", mu_init, "initial barrier parameter");
    v("bound_push", bound_push, "how far Ipopt pushes the warm start into the bounds");
    v("linear_solver", linear_solver, "Ipopt linear solver (mumps in Debian's build)");
    v("mumps_mem_percent", mumps_mem_percent, "MUMPS workspace over its estimate (%)");
    v("mumps_scaling", mumps_scaling, "MUMPS scaling: 0 none, 77 automatic (Ipopt's default)");
    v("mumps_pivot_order", mumps_pivot_order, "MUMPS ordering: 0 AMD, 7 automatic");
    v("min_refinement_steps", min_refinement_steps, "iterative refinement steps per solve");
    v("derivative_test", derivative_test, "none | first-order: Ipopt's derivative checker");
    v("derivative_test_tol", derivative_test_tol, "relative error flagged by the checker");
    v("derivative_test_perturbation", derivative_test_perturbation, "finite-difference step");
    v("print_level", print_level, "Ipopt console verbosity 0..12");
  }
  bool IsValid(std::string* error) const;
};

class IpoptRefiner : public Refiner {
 public:
  // Throws std::invalid_argument when the options are invalid or Ipopt fails to initialise.
  explicit IpoptRefiner(const IpoptRefinerOptions& options);
  ~IpoptRefiner() override;
  std::string_view name() const override { return "ipopt"; }
  RefineResult Refine(const RefineRequest& request) override;
  const IpoptRefinerOptions& options() const { return options_; }

 private:
  class Impl;
  IpoptRefinerOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace g2dp
