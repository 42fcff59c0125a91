// A Planner followed by a Refiner ("--planner X --refiner ipopt"): the wrapped planner's
// trajectory (and its S candidates, when it exposes them) is refined against the energy terms an
// optional factory builds for the call; the refiner's summary goes into the PlannerReport.
//
//   RefinedPlanner planner(std::move(base), CreateRefiner(registry, config.Child("refiner")));
//   Trajectory t = planner.Plan(input, &report);  // report.summary gains "refine: ..."
//
// The composition root's path from config (g2dp simulate --refiner pdm):
//
//   ConfigNode node = RefinerConfig("pdm", config.Child("refiner"));  // file + overrides
//   planner = WrapWithRefiner(std::move(planner), node, MakeRefineEnergies(node.Child("energy")));
//
// Candidates: a planner implementing CandidateSource, the `diffusion` planner itself, or a guided
// planner (unguided, grid, sparse_*: its sampler) hands all S samples of its last call to the
// refiner.
// Fallback: when the refiner (or the energy factory) throws, or returns no usable trajectory, the
// planner's trajectory is returned and the summary says so (status kFailed, returned_input).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/energy.h"
#include "core/planner.h"
#include "refine/refiner.h"

namespace g2dp {

// Implemented by planners that sample several trajectories (the diffusion planner's S samples).
class CandidateSource {
 public:
  virtual ~CandidateSource() = default;
  // Candidates of the last Plan call (global frame); empty when none.
  virtual const std::vector<Trajectory>& LastCandidates() const = 0;
};

// Builds the energy the refiner's objective uses for one call (ego frame of `input`); may return
// null for none.
using RefineEnergyFactory = std::function<std::unique_ptr<EnergyTerm>(const PlannerInput& input)>;

// The energy factory of a `refiner.energy` node (experiments/energy_context_factory.h:
// occupancy, cost_volume, context, terms); null when the node lists no terms. Throws ConfigError
// on bad options. Each call of the returned factory builds the terms for one planning call.
RefineEnergyFactory MakeRefineEnergies(const ConfigNode& energy_node);

class RefinedPlanner : public Planner {
 public:
  // `planner` and `refiner` must not be null (std::invalid_argument otherwise).
  RefinedPlanner(std::unique_ptr<Planner> planner, std::unique_ptr<Refiner> refiner,
                 RefineEnergyFactory energies = nullptr);

  std::string_view name() const override { return name_; }
  // Also forgets the previous step's result (the refiner's warm start, RefineRequest::previous).
  void Reset(const Scenario& scenario) override;
  Trajectory Plan(const PlannerInput& input, PlannerReport* report = nullptr) override;

  const RefineSummary& last_summary() const { return last_summary_; }
  Planner& base() { return *planner_; }

 private:
  // The candidates of the last base Plan call, or null when the planner exposes none.
  const std::vector<Trajectory>* Candidates(const PlannerInput& input, int poses);
  RefineResult RefineOrFallBack(const Trajectory& sample, const PlannerInput& input);

  std::unique_ptr<Planner> planner_;
  std::unique_ptr<Refiner> refiner_;
  RefineEnergyFactory energies_;
  std::string name_;
  RefineSummary last_summary_;
  Trajectory previous_;  // what the last Plan call returned; empty after Reset
  std::vector<Trajectory> diffusion_candidates_;
};

// The composition root's `--refiner` step: `planner` wrapped in a RefinedPlanner with the refiner
// the `refiner` config node names (refine/refiner.h CreateRefiner), or `planner` itself when the
// type is none (or absent). Throws like CreateRefiner on bad config.
std::unique_ptr<Planner> WrapWithRefiner(std::unique_ptr<Planner> planner,
                                         const ConfigNode& refiner_node,
                                         RefineEnergyFactory energies = nullptr);

// The refiner node for `name` (none | pdm | ipopt | nlopt | any registered refiner):
// the `refiner` map of the shipped file <dir>/refine_<name>.yaml when it exists (dir:
// $G2DP_REFINE_CONFIG_DIR, else experiments/configs relative to the working directory), with
// `overrides` (the config's `refiner` node, dotted overrides applied) merged over it key by key,
// and `type` set to `name`. An empty `name` takes overrides.type (default none). Throws ConfigError
// when overrides.type names another refiner than `name`.
ConfigNode RefinerConfig(const std::string& name, const ConfigNode& overrides);

}  // namespace g2dp
