// What the Ipopt and NLopt refiners share around a solver run: the time budget (one clock for
// both solvers), the refine loop around a solve, turning the solver's end point into a
// RefineResult (acceptance by feasibility, best-feasible fallback, input fallback), mapping the
// ego-frame solution back to the global frame, and re-attaching a longer sample's tail.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "refine/refiner.h"
#include "refine/trajectory_nlp.h"

namespace g2dp {

// How a solver run ended, in solver-neutral terms.
struct NlpSolveOutcome {
  enum class End { kConverged, kAcceptable, kBudget, kFailed };
  End end = End::kFailed;
  std::string solver_status;  // the solver's own code
  std::vector<double> x;      // the solver's final point (may be empty)
  int iterations = 0;
  int derivative_check_errors = -1;
};

// Chooses the returned point: the final x when its violation <= feasibility_tol (status from
// `outcome.end`: kSuccess, kApproximate, kBudgetExceeded; the best feasible iterate seen instead
// when that one's objective is lower), else the best feasible iterate seen
// (kApproximate / kBudgetExceeded), else the input (kFailed with the reason). Fills the summary
// (objective before = at the warm start; time from `time_ms`).
RefineResult FinishNlpRefine(const RefineRequest& request, std::string_view refiner,
                             TrajectoryNlp& nlp, const NlpSolveOutcome& outcome,
                             double objective_before, double feasibility_tol);

// The refined ego-frame prefix mapped to the global frame; when the sample is longer, its tail
// follows rigidly: p' = T_end' T_end^-1 p (T_end the sample's pose at the prefix's last index).
Trajectory AttachTail(const Trajectory& refined_ego, const Trajectory& sample, const Pose2& origin);

// The steady clock now, in milliseconds (differences give elapsed times).
double SteadyNowMs();

// The clock a refine call's time budget runs on: `none` (no time budget: the solver's count budget
// alone stops it, max_iter / max_eval, so a result is the same on every machine and under any
// load: the benchmark default), `wall` (steady clock: what a 10 Hz planner has, the real-time
// option) or `thread_cpu` (the calling thread's CPU time: independent of --threads and of other
// processes' load, but not of the CPU's speed or of cache contention).
enum class BudgetClock { kNone, kWall, kThreadCpu };
const char* BudgetClockToString(BudgetClock clock);
// Throws std::invalid_argument naming the value.
BudgetClock StringToBudgetClock(const std::string& name);
// Milliseconds on `clock` (differences give elapsed times); `none` measures the steady clock.
double ClockNowMs(BudgetClock clock);
// The budget a refine call ran under, for its summary: "max_iter 100" with `none`, else e.g.
// "max_iter 100 or 50 ms thread_cpu" (`count_budget` names the solver's count budget).
std::string DescribeBudget(std::string_view count_budget, BudgetClock clock, double max_time_ms);

// A time budget of max_ms on one clock, started at construction. Solvers poll Expired() once per
// iteration / evaluation and stop; the refiner then returns the best feasible point. With
// BudgetClock::kNone it never expires (ElapsedMs still reports the steady clock).
class RefineBudget {
 public:
  RefineBudget(BudgetClock clock, double max_ms);
  double ElapsedMs() const { return ClockNowMs(clock_) - start_ms_; }
  double RemainingMs() const { return max_ms_ - ElapsedMs(); }
  bool Expired() const { return clock_ != BudgetClock::kNone && ElapsedMs() >= max_ms_; }
  BudgetClock clock() const { return clock_; }

 private:
  BudgetClock clock_;
  double start_ms_;
  double max_ms_;
};

// One solver run on `nlp` from its warm start, stopping when `budget` expires.
using NlpSolveFunction =
    std::function<NlpSolveOutcome(TrajectoryNlp* nlp, const RefineBudget& budget)>;

// The refine loop both NLP refiners share: start the budget (max_time_ms on `clock`), validate
// the request, build the NLP (warm start = the sample), return the input (kInvalidInput) when the
// objective is not finite there, else run `solve` and finish with FinishNlpRefine. The summary's
// time_ms is the whole call on the budget's clock; its `budget` is DescribeBudget's.
RefineResult RunNlpRefine(const RefineRequest& request, std::string_view refiner,
                          const TrajectoryNlpOptions& options, std::string_view count_budget,
                          BudgetClock clock, double max_time_ms, const NlpSolveFunction& solve);

}  // namespace g2dp
