// The scenario types the generator builds: nuPlan's 14 challenge types and interPlan's
// nudge_around_parked_vehicle, high_traffic and jaywalking_pedestrian. Each type is a builder
// (lays out the road, the ego with its plan, the traffic that makes the situation) and a
// situation check (does the finished scenario really contain it?). Types are registered by
// name in a Registry through RegisterBuiltinScenarioTypes.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/registry.h"
#include "core/scenario.h"
#include "scenarios/scene_builder.h"

namespace g2dp {

struct ScenarioType {
  std::string name;
  std::string family;  // "nuplan" or "interplan"
  // Fills the builder: layout, ego, plan, traffic and facts.
  std::function<void(SceneBuilder& b)> build;
  // True when `scenario` contains the situation; otherwise `why` says what is missing.
  std::function<bool(const Scenario& scenario, const ScenarioFacts& facts, std::string* why)> check;
};

using ScenarioTypeRegistry = Registry<ScenarioType>;

// nuPlan's 14 types in nuplan_metrics.md section 5 order, and interPlan's three.
const std::vector<std::string>& NuplanScenarioTypes();
const std::vector<std::string>& InterplanScenarioTypes();

void RegisterBuiltinScenarioTypes(ScenarioTypeRegistry& registry);
// The registry with every built-in type (built once, read-only afterwards).
const ScenarioTypeRegistry& BuiltinScenarioTypes();

// Builders of the three families (scenario_types_road.cc, scenario_types_intersection.cc,
// scenario_types_interplan.cc).
void RegisterRoadScenarioTypes(ScenarioTypeRegistry& registry);
void RegisterIntersectionScenarioTypes(ScenarioTypeRegistry& registry);
void RegisterInterplanScenarioTypes(ScenarioTypeRegistry& registry);

}  // namespace g2dp
