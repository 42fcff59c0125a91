// RefinedPlanner: plan, then refine (see refined_planner.h).
#include "experiments/refined_planner.h"

#include <stdexcept>

namespace g2dp {

RefinedPlanner::RefinedPlanner(std::unique_ptr<Planner> planner, std::unique_ptr<Refiner> refiner,
                               RefineEnergyFactory energies)
    : planner_(std::move(planner)), refiner_(std::move(refiner)), energies_(std::move(energies)) {
  if (!planner_ || !refiner_) {
    throw std::invalid_argument("RefinedPlanner: planner and refiner must not be null");
  }
  name_ = std::string(planner_->name()) + "+" + std::string(refiner_->name());
}

Trajectory RefinedPlanner::Plan(const PlannerInput& input, PlannerReport* report) {
  const Trajectory sample = planner_->Plan(input, report);
  RefineRequest request;
  request.sample = &sample;
  request.input = &input;
  if (const auto* source = dynamic_cast<const CandidateSource*>(planner_.get())) {
    if (!source->LastCandidates().empty()) request.candidates = &source->LastCandidates();
  }
  std::unique_ptr<EnergyTerm> energy = energies_ ? energies_(input) : nullptr;
  if (energy) request.energies.push_back({energy.get(), 1.0});
  RefineResult result = refiner_->Refine(request);
  last_summary_ = result.summary;
  if (report) {
    if (!report->summary.empty()) report->summary += "; ";
    report->summary += "refine: " + result.summary.BriefReport();
  }
  return std::move(result.trajectory);
}

std::unique_ptr<Planner> WrapWithRefiner(std::unique_ptr<Planner> planner,
                                         const ConfigNode& refiner_node,
                                         RefineEnergyFactory energies) {
  const RefinerRegistry registry = MakeRefinerRegistry();
  std::unique_ptr<Refiner> refiner = CreateRefiner(registry, refiner_node);
  if (refiner->name() == "none") return planner;
  return std::make_unique<RefinedPlanner>(std::move(planner), std::move(refiner),
                                          std::move(energies));
}

}  // namespace g2dp
