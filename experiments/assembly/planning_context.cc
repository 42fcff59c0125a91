// The shared per-call planning context (see planning_context.h).
#include "experiments/assembly/planning_context.h"

#include <algorithm>
#include <chrono>

namespace g2dp {
bool PlanningContextOptions::IsValid(std::string* error) const {
  if (horizon < 1 || !(dt > 0.0)) {
    *error = "horizon must be >= 1 and dt > 0";
    return false;
  }
  return cost_volume.IsValid(error) && context.IsValid(error);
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

bool PlanningContext::CallKey::operator==(const CallKey& other) const {
  return input == other.input && frame == other.frame && time == other.time &&
         ego.x == other.ego.x && ego.y == other.ego.y && ego.heading == other.ego.heading;
}

PlanningContext::PlanningContext(const PlanningContextOptions& options, const ConfigNode& config)
    : options_(options), config_(config) {
  // Own deep copy: yaml-cpp nodes shared between threads are not safe to read concurrently.
  options_.occupancy_options.reset(YAML::Clone(options.occupancy_options));
}

void PlanningContext::Require(const ContextNeeds& needs, const std::string& consumer) {
  needs_ |= needs;
  if (!needs.cost_volume || builder_) return;
  if (options_.occupancy == "none") {
    throw ConfigError(config_.Where("occupancy") + " is none, but " + consumer +
                      " reads the cost volume (set an occupancy predictor there)");
  }
  predictor_ = MakeOccupancyPredictor(options_.occupancy,
                                      ConfigNode(options_.occupancy_options, config_.source(),
                                                 config_.PathOf("occupancy_options")));
  builder_ = std::make_unique<CostVolumeBuilder>(predictor_.get(), options_.cost_volume);
}

const EnergyContext& PlanningContext::For(const PlannerInput& input) {
  const CallKey key{&input, input.frame, input.time, input.ego.pose};
  if (cached_ && key == key_) return context_;
  context_ = EnergyContext();  // releases the previous cost volume, so the builder reuses it
  using Ms = std::chrono::duration<double, std::milli>;
  const auto start = std::chrono::steady_clock::now();
  std::shared_ptr<const CostVolume> volume;
  if (needs_.cost_volume) {
    volume = builder_->Build(input);
    predictions_ = builder_->predictions();
  }
  const auto built = std::chrono::steady_clock::now();
  cost_volume_ms_ = Ms(built - start).count();
  // The log is read only for oracle futures, which needs_ holds only when a term asks for them.
  context_ = MakeEnergyContext(input, std::move(volume), options_.horizon, options_.dt,
                               options_.context, needs_);
  context_ms_ = Ms(std::chrono::steady_clock::now() - built).count();
  key_ = key;
  cached_ = true;
  ++builds_;
  return context_;
}

void PlanningContext::Reset() {
  cached_ = false;
  context_ = EnergyContext();
  if (builder_) builder_->Reset();  // a reused prediction never crosses scenarios
}

}  // namespace g2dp
