// The post-hoc refinement stage: a Refiner takes the planner's trajectory (and optionally all S
// sampled candidates), the planner input and the shared energy terms, and returns a trajectory
// plus a status and a summary. A failed refinement returns the input and says why; refiners never
// throw inside a simulation loop (exceptions are for misconfiguration at construction only).
//
//   RefinerRegistry registry = MakeRefinerRegistry();      // RegisterBuiltinRefiners inside
//   std::unique_ptr<Refiner> refiner = CreateRefiner(registry, config.Child("refiner"));
//   RefineRequest request{&sample, &input};
//   request.energy = &weighted_sum;  // core/energy.h WeightedSum: the shared terms, weighted
//   RefineResult result = refiner->Refine(request);
//   if (!result.summary.ok()) log(result.summary.BriefReport());
//
// Config: `refiner.type = none | ipopt | nlopt | pdm`; each refiner's options live under its own
// name, e.g. `refiner.ipopt.max_iter = 50`, `refiner.ipopt.nlp.clearance = false`. The node may
// also hold `energy` (the objective's energy terms and their cost volume), which CreateRefiner
// ignores: the composition root builds those (experiments/assembly/refined_planner.h).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/config.h"
#include "core/energy.h"
#include "core/planner.h"
#include "core/registry.h"
#include "core/trajectory.h"

namespace g2dp {

enum class RefineStatus {
  kSuccess,         // converged; the refined trajectory is returned
  kApproximate,     // converged to a looser tolerance, or a feasible non-optimal point
  kBudgetExceeded,  // iteration / time budget hit; the best feasible point found is returned
  kFailed,          // no feasible point (or a numerical failure): the input is returned
  kInvalidInput,    // the request could not be refined (too short, non-finite): input returned
  kSkipped,         // the `none` refiner: the input is returned unchanged by design
};
const char* RefineStatusToString(RefineStatus status);
// Throws std::invalid_argument naming the value.
RefineStatus StringToRefineStatus(const std::string& name);

// What happened in one Refine call.
struct RefineSummary {
  std::string refiner;  // registry name
  RefineStatus status = RefineStatus::kFailed;
  std::string solver_status;  // the solver's own return code, e.g. "Solve_Succeeded"
  int iterations = 0;
  int evaluations = 0;  // distinct iterates at which the objective was evaluated
  double time_ms = 0.0;
  double objective_before = 0.0;      // objective at the input (warm start / the sample proposal)
  double objective_after = 0.0;       // objective at the returned trajectory
  double constraint_violation = 0.0;  // max bound / constraint violation at the returned point
  int num_candidates = 0;             // proposals considered (pdm) or candidates passed in
  int winner = -1;                    // index of the winning proposal (pdm), -1 otherwise
  std::string winner_name;            // e.g. "sample", "centerline+1.0m@0.6"
  bool returned_input = false;        // true when the output is the input trajectory
  std::string fallback_reason;        // why the input was returned (empty otherwise)
  int derivative_check_errors = -1;   // Ipopt derivative checker errors (-1: not run)
  std::string energy_breakdown;       // per-term energy values at the result, when known
  std::string warm_start;             // NLP refiners: where the solver started (sample | previous)
  std::string budget;  // NLP refiners: what could stop the solver, e.g. "max_iter 100"

  // kSuccess, kApproximate, kBudgetExceeded (a refined trajectory came back) or kSkipped.
  bool ok() const;
  // One line: "ipopt: success (Solve_Succeeded) 12 it 3.1 ms obj 4.2->1.3 viol 1e-9", then
  // " budget <budget>" when one is named and " energy drivable_area=0.02*10" (each term's value
  // times its weight) when the objective has terms.
  std::string BriefReport() const;
};

struct RefineResult {
  Trajectory trajectory;  // global frame, pose 0 = the current ego pose
  RefineSummary summary;
};

struct RefineRequest {
  const Trajectory* sample = nullptr;  // the planner's chosen trajectory, global frame
  const PlannerInput* input = nullptr;
  // All S sampled candidates (global frame), optional; pdm scores them as extra proposals.
  const std::vector<Trajectory>* candidates = nullptr;
  // The shared energy terms sum_i w_i E_i(x), x in the ego frame of the planning call (the frame
  // of core/energy.h: origin at PlannerInput::ego.pose); null for none. The NLP refiners add it
  // to their objective and report each term's value at the result.
  const WeightedSum* energy = nullptr;
  // What this refiner returned on the previous planning step of the same scenario (global frame,
  // its own start_time), for warm starts; null at a scenario's first step.
  const Trajectory* previous = nullptr;
};

class Refiner {
 public:
  virtual ~Refiner() = default;
  virtual std::string_view name() const = 0;
  // Never throws for algorithmic outcomes; returns the input with kFailed / kInvalidInput.
  virtual RefineResult Refine(const RefineRequest& request) = 0;
};

using RefinerRegistry = Registry<Refiner, const ConfigNode&>;

// Registers none, ipopt, nlopt and pdm (builtin_refiners.cc). Each factory receives the node
// `refiner.<name>` with that refiner's options.
void RegisterBuiltinRefiners(RefinerRegistry& registry);
RefinerRegistry MakeRefinerRegistry();

// Reads `type` (default "none") from the `refiner` node and creates it from `refiner.<type>`.
// Throws ConfigError for unknown keys in the node (other than the registered names, `type` and
// `energy`) and std::invalid_argument for unknown types.
std::unique_ptr<Refiner> CreateRefiner(const RefinerRegistry& registry, const ConfigNode& node);

// Returns the request's sample unchanged (status kSkipped): `refiner.type = none`.
class NoneRefiner : public Refiner {
 public:
  std::string_view name() const override { return "none"; }
  RefineResult Refine(const RefineRequest& request) override;
};

// Checks a request: sample and input present, >= 2 poses, dt > 0, finite poses. On failure
// returns false and fills `result` with the input (or an empty trajectory) and kInvalidInput.
bool ValidateRequest(const RefineRequest& request, std::string_view refiner, RefineResult* result);

// The result that hands the input back with `status` and `reason`.
RefineResult ReturnInput(const RefineRequest& request, std::string_view refiner,
                         RefineStatus status, const std::string& reason);

}  // namespace g2dp
