// A Planner followed by a Refiner ("--planner X --refiner ipopt"): the wrapped planner's
// trajectory (and its S candidates, when it exposes them) is refined against the energy terms an
// optional factory builds for the call; the refiner's summary goes into the PlannerReport.
//
//   RefinedPlanner planner(std::move(base), CreateRefiner(registry, config.Child("refiner")));
//   Trajectory t = planner.Plan(input, &report);  // report.summary gains "refine: ..."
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

class RefinedPlanner : public Planner {
 public:
  // `planner` and `refiner` must not be null (std::invalid_argument otherwise).
  RefinedPlanner(std::unique_ptr<Planner> planner, std::unique_ptr<Refiner> refiner,
                 RefineEnergyFactory energies = nullptr);

  std::string_view name() const override { return name_; }
  void Reset(const Scenario& scenario) override { planner_->Reset(scenario); }
  Trajectory Plan(const PlannerInput& input, PlannerReport* report = nullptr) override;

  const RefineSummary& last_summary() const { return last_summary_; }
  Planner& base() { return *planner_; }

 private:
  std::unique_ptr<Planner> planner_;
  std::unique_ptr<Refiner> refiner_;
  RefineEnergyFactory energies_;
  std::string name_;
  RefineSummary last_summary_;
};

// The composition root's `--refiner` step: `planner` wrapped in a RefinedPlanner with the refiner
// the `refiner` config node names (refine/refiner.h CreateRefiner), or `planner` itself when the
// type is none (or absent). Throws like CreateRefiner on bad config.
std::unique_ptr<Planner> WrapWithRefiner(std::unique_ptr<Planner> planner,
                                         const ConfigNode& refiner_node,
                                         RefineEnergyFactory energies = nullptr);

}  // namespace g2dp
