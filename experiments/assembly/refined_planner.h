// A Planner followed by a Refiner ("--planner X --refiner ipopt"): the wrapped planner's
// trajectory (and its S candidates, when it implements CandidateSource) is refined against the
// refiner's energy terms, built for the call from the planning context that the wrapped planner
// shares (a guided planner's) or that the refiner's `energy` node configures (any other planner);
// the refiner's summary, with each term's value, goes into the PlannerReport.
//
// The composition root's path from config (g2dp simulate --refiner ipopt):
//
//   ConfigNode node = RefinerConfig("ipopt", config.Child("refiner"));  // file + overrides
//   planner = WrapWithRefiner(std::move(planner), node);
//   Trajectory t = planner->Plan(input, &report);  // report.summary gains "refine: ..."
//
// The refiner's `energy` node: `terms` ([{name, weight, options}], guidance/energy_registry.h)
// and, only when the wrapped planner has no planning context of its own, that context's options
// (occupancy, occupancy_options, cost_volume, context: experiments/assembly/planning_context.h).
// Around a guided planner those keys are an error: the one context is configured in the planner
// file (e.g. planner.occupancy=constant_velocity), so guidance and refiner read one cost volume.
// Fallback: when the refiner (or building its terms) throws, or returns no usable trajectory, the
// planner's trajectory is returned and the summary says so (status kFailed, returned_input).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/energy.h"
#include "core/planner.h"
#include "experiments/assembly/planning_context.h"
#include "guidance/energy_registry.h"
#include "refine/refiner.h"

namespace g2dp {

// The refiner's objective terms and the context they are built from for each call; no terms (or
// no context) means no energy in the objective.
struct RefineEnergies {
  std::shared_ptr<PlanningContext> context;
  std::vector<EnergyTermSpec> terms;
};

// The terms of a `refiner.energy` node, reading the context `shared` (a guided planner's) or, when
// null, a context of their own configured by the node. Declares the terms' needs on the context.
// Throws ConfigError on bad terms or options, on context options beside a shared context, and on a
// term that reads a cost volume without an occupancy predictor.
RefineEnergies ReadRefineEnergies(const ConfigNode& energy_node,
                                  std::shared_ptr<PlanningContext> shared);

class RefinedPlanner : public Planner {
 public:
  // `planner` and `refiner` must not be null (std::invalid_argument otherwise).
  RefinedPlanner(std::unique_ptr<Planner> planner, std::unique_ptr<Refiner> refiner,
                 RefineEnergies energies = {});

  std::string_view name() const override { return name_; }
  // Also forgets the previous step's result (the refiner's warm start, RefineRequest::previous).
  void Reset(const Scenario& scenario) override;
  Trajectory Plan(const PlannerInput& input, PlannerReport* report = nullptr) override;

  const RefineSummary& last_summary() const { return last_summary_; }
  Planner& base() { return *planner_; }

  // What the refiner returned over the calls since Reset: the planner's own trajectory
  // (RefineSummary::returned_input: pdm's sample won, or an NLP refiner fell back), a pdm
  // proposal derived from the planner's trajectories (winner named sample..., candidate...,
  // the raw sample included), or pdm's emergency brake.
  struct ScenarioRefines {
    int calls = 0, kept_sample = 0, from_sample = 0, emergency_brake = 0;
  };
  const ScenarioRefines& scenario_refines() const { return refines_; }

 private:
  // The candidates of the last base Plan call, or null when the planner exposes none.
  const std::vector<Trajectory>* Candidates(const PlannerInput& input);
  RefineResult RefineOrFallBack(const Trajectory& sample, const PlannerInput& input);

  std::unique_ptr<Planner> planner_;
  std::unique_ptr<Refiner> refiner_;
  RefineEnergies energies_;
  std::string name_;
  RefineSummary last_summary_;
  Trajectory previous_;  // what the last Plan call returned; empty after Reset
  std::vector<Trajectory> candidates_;
  ScenarioRefines refines_;
};

// The composition root's `--refiner` step: `planner` wrapped in a RefinedPlanner with the refiner
// the `refiner` config node names (refine/refiner.h CreateRefiner) and the terms of its `energy`
// node (ReadRefineEnergies, sharing a guided planner's context), or `planner` itself when the type
// is none (or absent). Throws like CreateRefiner and ReadRefineEnergies on bad config.
std::unique_ptr<Planner> WrapWithRefiner(std::unique_ptr<Planner> planner,
                                         const ConfigNode& refiner_node);

// The refiner node for `name` (none | pdm | ipopt | nlopt | any registered refiner):
// the `refiner` map of the shipped file <dir>/refine_<name>.yaml when it exists (dir:
// $G2DP_REFINE_CONFIG_DIR, else experiments/configs relative to the working directory), with
// `overrides` (the config's `refiner` node, dotted overrides applied) merged over it key by key,
// and `type` set to `name`. An empty `name` takes overrides.type (default none). Throws ConfigError
// when overrides.type names another refiner than `name`.
ConfigNode RefinerConfig(const std::string& name, const ConfigNode& overrides);

}  // namespace g2dp
