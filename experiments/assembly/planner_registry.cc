// Planner registration (see planner_registry.h).
#include "experiments/assembly/planner_registry.h"

#include "diffusion/diffusion_planner.h"
#include "evaluation/baseline_planners.h"
#include "experiments/assembly/guided_planner_factory.h"

namespace g2dp {

void RegisterBuiltinPlanners(PlannerRegistry& registry) {
  registry.Register(
      "log_replay", "the expert log (privileged; the Expert row)",
      [](const ConfigNode& config) -> std::unique_ptr<Planner> {
        return std::make_unique<LogReplayPlanner>(ReadOptions<BaselinePlannerOptions>(config));
      });
  registry.Register("constant_velocity", "straight on at the current speed",
                    [](const ConfigNode& config) -> std::unique_ptr<Planner> {
                      return std::make_unique<ConstantVelocityPlanner>(
                          ReadOptions<BaselinePlannerOptions>(config));
                    });
  registry.Register("idm", "route centreline at IDM speed, lead detection and red lights",
                    [](const ConfigNode& config) -> std::unique_ptr<Planner> {
                      return std::make_unique<IdmPlanner>(ReadOptions<IdmPlannerOptions>(config));
                    });
}

PlannerRegistry BuiltinPlannerRegistry() {
  PlannerRegistry registry("planner");
  RegisterBuiltinPlanners(registry);
  RegisterDiffusionPlanners(registry);
  RegisterGuidedPlanners(registry);
  return registry;
}

}  // namespace g2dp
