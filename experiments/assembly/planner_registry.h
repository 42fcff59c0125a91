// The planner extension point: planners are created by name from a config subtree. Built-in
// baselines are registered by RegisterBuiltinPlanners; other folders add their own
// Register...Planners(PlannerRegistry&) and one call in BuiltinPlannerRegistry().
#pragma once

#include <memory>

#include "core/config.h"
#include "core/planner.h"
#include "core/registry.h"

namespace g2dp {

using PlannerRegistry = Registry<Planner, const ConfigNode&>;

// log_replay, idm, constant_velocity (evaluation/baseline_planners.h).
void RegisterBuiltinPlanners(PlannerRegistry& registry);

// A registry holding every planner this build knows.
PlannerRegistry BuiltinPlannerRegistry();

}  // namespace g2dp
