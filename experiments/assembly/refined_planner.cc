// RefinedPlanner: plan, then refine (see refined_planner.h).
#include "experiments/assembly/refined_planner.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "experiments/assembly/guided_planner_factory.h"

namespace g2dp {
namespace {

std::string RefineConfigDir() {
  const char* dir = std::getenv("G2DP_REFINE_CONFIG_DIR");
  return dir != nullptr ? dir : "experiments/configs";
}

bool Usable(const Trajectory& t) { return t.size() >= 2 && t.dt > 0.0; }

}  // namespace

// Keys of a refiner's `energy` node that configure a planning context.
const char* const kContextKeys[] = {"occupancy", "occupancy_options", "cost_volume",
                                    "context",   "horizon",           "dt"};

RefineEnergies ReadRefineEnergies(const ConfigNode& energy_node,
                                  std::shared_ptr<PlanningContext> shared) {
  for (const std::string& key : energy_node.Keys()) {
    const bool context_key =
        std::find(std::begin(kContextKeys), std::end(kContextKeys), key) != std::end(kContextKeys);
    if (key != "terms" && !context_key) {
      std::vector<std::string> known(std::begin(kContextKeys), std::end(kContextKeys));
      known.push_back("terms");
      throw ConfigError(energy_node.Where(key) + " is not a known key" + DidYouMean(key, known) +
                        "; known: " + JoinNames(known));
    }
    if (context_key && shared) {
      throw ConfigError(energy_node.Where(key) +
                        ": the planner shares its planning context with the refiner; set " + key +
                        " in the planner's config (e.g. planner." + key + "=...)");
    }
  }
  EnergyRegistry registry("energy term");
  RegisterBuiltinEnergies(registry);
  RefineEnergies energies;
  if (!energy_node.Has("terms")) return energies;
  energies.terms = ReadEnergyTermSpecs(energy_node.Child("terms"), registry);
  if (energies.terms.empty()) return energies;
  energies.context = shared;
  if (!energies.context) {
    YAML::Node context_yaml(YAML::NodeType::Map);
    for (const char* key : kContextKeys) {
      if (energy_node.Has(key)) context_yaml[key] = YAML::Clone(energy_node.yaml()[key]);
    }
    const ConfigNode context_node(context_yaml, energy_node.source(), energy_node.path());
    energies.context = std::make_shared<PlanningContext>(
        ReadOptions<PlanningContextOptions>(context_node), context_node);
  }
  energies.context->Require(NeedsOf(energies.terms), energy_node.Where("terms"));
  return energies;
}

RefinedPlanner::RefinedPlanner(std::unique_ptr<Planner> planner, std::unique_ptr<Refiner> refiner,
                               RefineEnergies energies)
    : planner_(std::move(planner)), refiner_(std::move(refiner)), energies_(std::move(energies)) {
  if (!planner_ || !refiner_) {
    throw std::invalid_argument("RefinedPlanner: planner and refiner must not be null");
  }
  name_ = std::string(planner_->name()) + "+" + std::string(refiner_->name());
}

const std::vector<Trajectory>* RefinedPlanner::Candidates(const PlannerInput& input) {
  const auto* source = dynamic_cast<const CandidateSource*>(planner_.get());
  if (source == nullptr) return nullptr;
  candidates_ = source->LastCandidates(input);
  return candidates_.empty() ? nullptr : &candidates_;
}

RefineResult RefinedPlanner::RefineOrFallBack(const Trajectory& sample, const PlannerInput& input) {
  RefineRequest request;
  request.sample = &sample;
  request.input = &input;
  request.previous = previous_.empty() ? nullptr : &previous_;
  std::string error;
  try {
    request.candidates = Candidates(input);
    std::unique_ptr<WeightedSum> energy;
    if (energies_.context && !energies_.terms.empty()) {
      energy = BuildWeightedSum(energies_.context->For(input), energies_.terms);
    }
    request.energy = energy.get();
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
  if (energies_.context) energies_.context->Reset();
  previous_ = Trajectory{};
  refines_ = ScenarioRefines{};
}

Trajectory RefinedPlanner::Plan(const PlannerInput& input, PlannerReport* report) {
  const Trajectory sample = planner_->Plan(input, report);
  RefineResult result = RefineOrFallBack(sample, input);
  last_summary_ = result.summary;
  const std::string& winner = result.summary.winner_name;
  ++refines_.calls;
  refines_.kept_sample += result.summary.returned_input;
  refines_.from_sample += winner.rfind("sample", 0) == 0 || winner.rfind("candidate", 0) == 0;
  refines_.emergency_brake += winner.rfind("emergency_brake", 0) == 0;
  if (report) {
    if (!report->summary.empty()) report->summary += "; ";
    report->summary += "refine: " + result.summary.BriefReport();
  }
  previous_ = result.trajectory;
  return std::move(result.trajectory);
}

std::unique_ptr<Planner> WrapWithRefiner(std::unique_ptr<Planner> planner,
                                         const ConfigNode& refiner_node) {
  const RefinerRegistry registry = MakeRefinerRegistry();
  std::unique_ptr<Refiner> refiner = CreateRefiner(registry, refiner_node);
  if (refiner->name() == "none") return planner;
  const auto* guided = dynamic_cast<const GuidedPlanner*>(planner.get());
  RefineEnergies energies = ReadRefineEnergies(refiner_node.Child("energy"),
                                               guided ? guided->planning_context() : nullptr);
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
