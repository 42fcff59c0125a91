// RefinedPlanner: plan, then refine (see refined_planner.h).
#include "experiments/refined_planner.h"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "diffusion/diffusion_planner.h"
#include "experiments/config_merge.h"
#include "experiments/energy_context_factory.h"
#include "experiments/guided_planner_factory.h"

namespace g2dp {
namespace {

std::string RefineConfigDir() {
  const char* dir = std::getenv("G2DP_REFINE_CONFIG_DIR");
  return dir != nullptr ? dir : "experiments/configs";
}

// The S samples of the diffusion planner's last call, global frame (empty when not finite);
// `poses` is the pose count of each (the planner's selected trajectory has as many).
void DiffusionCandidates(const DiffusionPlanner& planner, const PlannerInput& input, int poses,
                         std::vector<Trajectory>* out) {
  out->clear();
  const SampleResult& result = planner.last_result();
  if (!result.finite || poses < 1) return;
  const size_t count = result.x0.size() / (static_cast<size_t>(poses) * 4);
  for (size_t s = 0; s < count; ++s) out->push_back(planner.Candidate(static_cast<int>(s), input));
}

bool Usable(const Trajectory& t) { return t.size() >= 2 && t.dt > 0.0; }

}  // namespace

RefinedPlanner::RefinedPlanner(std::unique_ptr<Planner> planner, std::unique_ptr<Refiner> refiner,
                               RefineEnergyFactory energies)
    : planner_(std::move(planner)), refiner_(std::move(refiner)), energies_(std::move(energies)) {
  if (!planner_ || !refiner_) {
    throw std::invalid_argument("RefinedPlanner: planner and refiner must not be null");
  }
  name_ = std::string(planner_->name()) + "+" + std::string(refiner_->name());
}

const std::vector<Trajectory>* RefinedPlanner::Candidates(const PlannerInput& input, int poses) {
  if (const auto* source = dynamic_cast<const CandidateSource*>(planner_.get())) {
    return source->LastCandidates().empty() ? nullptr : &source->LastCandidates();
  }
  const auto* diffusion = dynamic_cast<const DiffusionPlanner*>(planner_.get());
  if (const auto* guided = dynamic_cast<const GuidedPlanner*>(planner_.get())) {
    diffusion = &guided->diffusion();
  }
  if (diffusion != nullptr) {
    DiffusionCandidates(*diffusion, input, poses, &diffusion_candidates_);
    return diffusion_candidates_.empty() ? nullptr : &diffusion_candidates_;
  }
  return nullptr;
}

RefineResult RefinedPlanner::RefineOrFallBack(const Trajectory& sample, const PlannerInput& input) {
  RefineRequest request;
  request.sample = &sample;
  request.input = &input;
  request.previous = previous_.empty() ? nullptr : &previous_;
  std::string error;
  try {
    request.candidates = Candidates(input, sample.size());
    std::unique_ptr<EnergyTerm> energy = energies_ ? energies_(input) : nullptr;
    if (energy) request.energies.push_back({energy.get(), 1.0});
    RefineResult result = refiner_->Refine(request);
    if (Usable(result.trajectory)) return result;
    error = "the refiner returned " + std::to_string(result.trajectory.size()) + " poses";
  } catch (const std::exception& e) {
    error = std::string("exception: ") + e.what();
  }
  return ReturnInput(request, refiner_->name(), RefineStatus::kFailed, error);
}

void RefinedPlanner::Reset(const Scenario& scenario) {
  planner_->Reset(scenario);
  previous_ = Trajectory{};
}

Trajectory RefinedPlanner::Plan(const PlannerInput& input, PlannerReport* report) {
  const Trajectory sample = planner_->Plan(input, report);
  RefineResult result = RefineOrFallBack(sample, input);
  last_summary_ = result.summary;
  if (report) {
    if (!report->summary.empty()) report->summary += "; ";
    report->summary += "refine: " + result.summary.BriefReport();
  }
  previous_ = result.trajectory;
  return std::move(result.trajectory);
}

RefineEnergyFactory MakeRefineEnergies(const ConfigNode& energy_node) {
  std::shared_ptr<EnergyContextFactory> factory = MakeEnergyContextFactory(energy_node);
  if (!factory) return nullptr;
  return [factory](const PlannerInput& input) -> std::unique_ptr<EnergyTerm> {
    return factory->MakeEnergy(input);
  };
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

ConfigNode RefinerConfig(const std::string& name, const ConfigNode& overrides) {
  std::string type = name;
  if (overrides.Has("type")) {
    const std::string given = config_internal::ReadScalar<std::string>(overrides, "type");
    if (!type.empty() && given != type) {
      throw ConfigError(overrides.Where("type") + " is '" + given + "' but --refiner is '" + type +
                        "' (give one of them)");
    }
    type = given;
  }
  if (type.empty()) type = "none";
  const std::string path = RefineConfigDir() + "/refine_" + type + ".yaml";
  YAML::Node base(YAML::NodeType::Map);
  std::string source = overrides.source();
  if (std::filesystem::exists(path)) {
    const ConfigNode file = ConfigNode::FromFile(path);
    if (file.Has("refiner")) base = file.Child("refiner").yaml();
    source = path + " + " + (source.empty() ? "overrides" : source);
  }
  YAML::Node merged = MergeYaml(base, overrides.yaml());
  merged["type"] = type;
  return ConfigNode(merged, source, overrides.path().empty() ? "refiner" : overrides.path());
}

}  // namespace g2dp
