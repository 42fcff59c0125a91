// Per-call energy contexts and weighted sums from config (see energy_context_factory.h).
#include "experiments/energy_context_factory.h"

#include <algorithm>
#include <chrono>

namespace g2dp {

bool EnergySetupOptions::IsValid(std::string* error) const {
  if (horizon < 1 || !(dt > 0.0)) {
    *error = "horizon must be >= 1 and dt > 0";
    return false;
  }
  if (terms && !terms.IsNull() && !terms.IsSequence()) {
    *error = "terms must be a list of {name, weight, options}";
    return false;
  }
  return cost_volume.IsValid(error) && context.IsValid(error);
}

bool TermsNeedOracle(const std::vector<EnergyTermSpec>& specs) {
  for (const EnergyTermSpec& spec : specs) {
    if (spec.name == "sparse" && spec.options.Has("neighbours") &&
        spec.options.yaml()["neighbours"].as<std::string>() == "oracle") {
      return true;
    }
  }
  return false;
}

bool TermsNeedCostVolume(const std::vector<EnergyTermSpec>& specs) {
  for (const EnergyTermSpec& spec : specs) {
    if (spec.name == "grid") return true;
  }
  return false;
}

std::unique_ptr<OccupancyPredictor> MakeOccupancyPredictor(const std::string& name,
                                                           const ConfigNode& options) {
  OccupancyPredictorRegistry predictors("occupancy predictor");
  RegisterBuiltinOccupancyPredictors(predictors);
  const std::vector<std::string> known = predictors.Names();
  std::vector<std::string> unknown;  // keys that name no predictor
  const std::vector<std::string> keys =
      options.IsMap() ? options.Keys() : std::vector<std::string>{};
  for (const std::string& key : keys) {
    if (std::find(known.begin(), known.end(), key) == known.end()) unknown.push_back(key);
  }
  if (unknown.size() == keys.size()) return predictors.Create(name, options);  // not keyed
  if (!unknown.empty()) {
    throw ConfigError(options.Where(unknown.front()) +
                      " mixes predictor options with per-predictor keys (" + JoinNames(known) +
                      "); put it under one predictor");
  }
  return predictors.Create(name, options.Child(name));
}

EnergyContextFactory::EnergyContextFactory(const EnergySetupOptions& options,
                                           const ConfigNode& config)
    : registry_("energy term"), options_(options) {
  // Own deep copies: the terms' options are read on every call, from this factory's thread only
  // (yaml-cpp nodes shared between threads are not safe to read concurrently).
  options_.terms.reset(YAML::Clone(options.terms));
  options_.occupancy_options.reset(YAML::Clone(options.occupancy_options));
  RegisterBuiltinEnergies(registry_);
  specs_ = ReadEnergyTermSpecs(ConfigNode(options_.terms, config.source(), config.PathOf("terms")),
                               registry_);
  uses_oracle_ = TermsNeedOracle(specs_);
  if (!TermsNeedCostVolume(specs_)) return;
  if (options_.occupancy == "none") {
    throw ConfigError(config.Where("occupancy") +
                      " is none, but the grid term needs a cost volume (set a predictor)");
  }
  predictor_ = MakeOccupancyPredictor(
      options_.occupancy,
      ConfigNode(options_.occupancy_options, config.source(), config.PathOf("occupancy_options")));
  builder_ = std::make_unique<CostVolumeBuilder>(predictor_.get(), options_.cost_volume);
}

EnergyContext EnergyContextFactory::MakeContext(const PlannerInput& input) {
  const auto start = std::chrono::steady_clock::now();
  std::shared_ptr<const CostVolume> volume = builder_ ? builder_->Build(input) : nullptr;
  cost_volume_ms_ =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  PlannerInput honest = input;
  if (!uses_oracle_) honest.scenario = nullptr;
  return MakeEnergyContext(honest, std::move(volume), options_.horizon, options_.dt,
                           options_.context);
}

std::unique_ptr<WeightedSum> EnergyContextFactory::MakeEnergy(const PlannerInput& input) {
  if (specs_.empty()) return nullptr;
  return BuildWeightedSum(registry_, MakeContext(input), specs_);
}

std::unique_ptr<EnergyContextFactory> MakeEnergyContextFactory(const ConfigNode& node) {
  const auto options = ReadOptions<EnergySetupOptions>(node);
  auto factory = std::make_unique<EnergyContextFactory>(options, node);
  if (factory->empty()) return nullptr;
  return factory;
}

}  // namespace g2dp
