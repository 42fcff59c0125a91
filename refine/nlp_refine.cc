// Solver-neutral finishing of an NLP refinement (see nlp_refine.h).
#include "refine/nlp_refine.h"

#include <time.h>

#include <chrono>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace g2dp {
namespace {

RefineStatus StatusOfEnd(NlpSolveOutcome::End end) {
  switch (end) {
    case NlpSolveOutcome::End::kConverged:
      return RefineStatus::kSuccess;
    case NlpSolveOutcome::End::kAcceptable:
      return RefineStatus::kApproximate;
    case NlpSolveOutcome::End::kBudget:
      return RefineStatus::kBudgetExceeded;
    case NlpSolveOutcome::End::kFailed:
      return RefineStatus::kApproximate;  // failed to converge, but the point is feasible
  }
  return RefineStatus::kApproximate;
}

// "name=value*weight ..." of each term at `ego`; empty without terms.
std::string EnergyBreakdown(const WeightedSum* energy, const Trajectory& ego) {
  if (energy == nullptr || energy->empty()) return "";
  double total = 0.0;
  if (!energy->Evaluate(ego, &total, nullptr)) return "non-finite";
  return energy->Breakdown();
}

}  // namespace

const char* BudgetClockToString(BudgetClock clock) {
  switch (clock) {
    case BudgetClock::kNone:
      return "none";
    case BudgetClock::kWall:
      return "wall";
    case BudgetClock::kThreadCpu:
      return "thread_cpu";
  }
  return "none";
}

BudgetClock StringToBudgetClock(const std::string& name) {
  if (name == "none") return BudgetClock::kNone;
  if (name == "wall") return BudgetClock::kWall;
  if (name == "thread_cpu") return BudgetClock::kThreadCpu;
  throw std::invalid_argument("budget clock must be none, wall or thread_cpu, not '" + name + "'");
}

double ClockNowMs(BudgetClock clock) {
  if (clock != BudgetClock::kThreadCpu) return SteadyNowMs();
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return 1e3 * static_cast<double>(now.tv_sec) + 1e-6 * static_cast<double>(now.tv_nsec);
}

std::string DescribeBudget(std::string_view count_budget, BudgetClock clock, double max_time_ms) {
  std::string out(count_budget);
  if (clock == BudgetClock::kNone) return out;
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), " or %g ms %s", max_time_ms, BudgetClockToString(clock));
  return out + buffer;
}

RefineBudget::RefineBudget(BudgetClock clock, double max_ms)
    : clock_(clock), start_ms_(ClockNowMs(clock)), max_ms_(max_ms) {}

double SteadyNowMs() {
  using namespace std::chrono;
  return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}

Trajectory AttachTail(const Trajectory& refined_ego, const Trajectory& sample,
                      const Pose2& origin) {
  Trajectory out = refined_ego.ToGlobalFrom(origin);
  for (Pose2& p : out.poses) p.heading = WrapAngle(p.heading);
  const int n = refined_ego.size();
  if (sample.size() <= n) return out;
  const Pose2 old_end = sample.poses[n - 1];
  const Pose2 new_end = out.poses.back();
  for (int k = n; k < sample.size(); ++k) {
    Pose2 p = ToGlobal(new_end, ToLocal(old_end, sample.poses[k]));
    p.heading = WrapAngle(p.heading);
    out.poses.push_back(p);
  }
  return out;
}

RefineResult FinishNlpRefine(const RefineRequest& request, std::string_view refiner,
                             TrajectoryNlp& nlp, const NlpSolveOutcome& outcome,
                             double objective_before, double feasibility_tol) {
  const std::vector<double>* chosen = nullptr;
  RefineStatus status = RefineStatus::kFailed;
  double violation = 0.0;
  if (!outcome.x.empty() && nlp.Evaluate(outcome.x.data()) &&
      (violation = nlp.Violation()) <= feasibility_tol) {
    chosen = &outcome.x;
    status = StatusOfEnd(outcome.end);
    // A budget can stop a solver mid line search: keep the best feasible iterate if it is lower.
    if (!nlp.best_feasible().empty() && nlp.best_feasible_objective() < nlp.objective()) {
      chosen = &nlp.best_feasible();
    }
  } else if (!nlp.best_feasible().empty()) {
    chosen = &nlp.best_feasible();
    status = outcome.end == NlpSolveOutcome::End::kBudget ? RefineStatus::kBudgetExceeded
                                                          : RefineStatus::kApproximate;
  }
  RefineResult result;
  if (!chosen) {
    char reason[160];
    std::snprintf(reason, sizeof(reason), "no feasible point (%s, violation %.3g)",
                  outcome.solver_status.c_str(), violation);
    result = ReturnInput(request, refiner, RefineStatus::kFailed, reason);
    result.summary.objective_after = objective_before;
    result.summary.constraint_violation = violation;
    result.summary.energy_breakdown =
        EnergyBreakdown(request.energy, request.sample->InFrame(request.input->ego.pose));
  } else {
    const std::vector<double> x = *chosen;  // a copy: Evaluate may replace best_feasible()
    nlp.Evaluate(x.data());
    const Trajectory ego = nlp.ToTrajectory(x.data());
    result.trajectory = AttachTail(ego, *request.sample, request.input->ego.pose);
    result.summary.refiner = std::string(refiner);
    result.summary.status = status;
    result.summary.objective_after = nlp.objective();
    result.summary.constraint_violation = nlp.Violation();
    result.summary.energy_breakdown = EnergyBreakdown(request.energy, ego);
  }
  result.summary.solver_status = outcome.solver_status;
  result.summary.warm_start = nlp.warm_start();
  result.summary.iterations = outcome.iterations;
  result.summary.evaluations = nlp.evaluations();
  result.summary.objective_before = objective_before;
  result.summary.derivative_check_errors = outcome.derivative_check_errors;
  result.summary.num_candidates =
      request.candidates ? static_cast<int>(request.candidates->size()) : 0;
  return result;
}

RefineResult RunNlpRefine(const RefineRequest& request, std::string_view refiner,
                          const TrajectoryNlpOptions& options, std::string_view count_budget,
                          BudgetClock clock, double max_time_ms, const NlpSolveFunction& solve) {
  const RefineBudget budget(clock, max_time_ms);
  RefineResult result;
  if (!ValidateRequest(request, refiner, &result)) return result;
  TrajectoryNlp nlp(options, MakeNlpScene(request, options));
  if (!nlp.Evaluate(nlp.initial_guess().data())) {
    result = ReturnInput(request, refiner, RefineStatus::kInvalidInput,
                         "objective not finite at the sample");
  } else {
    const double objective_before = nlp.objective();
    const NlpSolveOutcome outcome = solve(&nlp, budget);
    result =
        FinishNlpRefine(request, refiner, nlp, outcome, objective_before, options.feasibility_tol);
  }
  result.summary.time_ms = budget.ElapsedMs();
  result.summary.budget = DescribeBudget(count_budget, clock, max_time_ms);
  return result;
}

}  // namespace g2dp
