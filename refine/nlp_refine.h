// What the Ipopt and NLopt refiners share around a solver run: turning the solver's end point into
// a RefineResult (acceptance by feasibility, best-feasible fallback, input fallback), mapping the
// ego-frame solution back to the global frame, and re-attaching a longer sample's tail.
#pragma once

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

}  // namespace g2dp
