// Guided diffusion planners, assembled from the named strategy files
// experiments/configs/guidance/<name>.yaml (unguided, grid, grid_dagger, sparse_oracle,
// sparse_predicted): per planning call
//
//   occupancy predictor -> cost volume (only when a term needs it) -> EnergyContext
//     -> guidance hook (guidance/guidance_strategy.h) -> DiffusionPlanner's sampler.
//
// The planner's config subtree is merged over the file (maps merge key by key, the subtree wins),
// so `g2dp simulate --planner grid planner.guidance.scale=0.8 planner.guidance.window=[6,9]`
// switches scale and window. Files are looked up in $G2DP_GUIDANCE_CONFIG_DIR, else
// experiments/configs/guidance relative to the working directory.
#pragma once

#include <memory>
#include <string>

#include "core/config.h"
#include "experiments/planner_registry.h"
#include "guidance/energy_context.h"
#include "occupancy/cost_volume_builder.h"

namespace g2dp {

struct GuidedPlannerOptions {
  std::string model = "g2dp";      // checkpoint family; diffusion.checkpoint defaults to
                                   // checkpoints/<model>
  std::string occupancy = "none";  // occupancy predictor (oracle, constant_velocity, unet) or none
  YAML::Node occupancy_options;    // the predictor's own options
  CostVolumeOptions cost_volume;   // fusion psi = gamma O + (1 - gamma) R
  YAML::Node diffusion;            // DiffusionPlannerOptions
  YAML::Node guidance;             // GuidanceOptions
  int horizon = 30;                // future poses of the model's trajectories
  double dt = 0.1;                 // s between them

  template <typename V>
  void Visit(V& v) {
    v("model", model, "denoiser checkpoint family: checkpoints/<model> unless diffusion sets one");
    v("occupancy", occupancy, "occupancy predictor for the cost volume, or none");
    v("occupancy_options", occupancy_options, "the predictor's options");
    v("cost_volume", cost_volume, "cost-volume fusion options");
    v("diffusion", diffusion, "diffusion planner options (sampler, samples, checkpoint)");
    v("guidance", guidance, "guidance strategy options (guidance/guidance_strategy.h)");
    v("horizon", horizon, "future poses per trajectory (the model's)");
    v("dt", dt, "s between trajectory poses (the model's)");
  }
  bool IsValid(std::string* error) const;
};

// The named file merged with `overrides`; throws ConfigError naming the file when it is missing.
ConfigNode GuidedPlannerConfig(const std::string& name, const ConfigNode& overrides);

// Registers unguided, grid, grid_dagger, sparse_oracle and sparse_predicted.
void RegisterGuidedPlanners(PlannerRegistry& registry);

// A guided planner from an already merged config (GuidedPlannerOptions); `name` is its name.
std::unique_ptr<Planner> MakeGuidedPlanner(const std::string& name, const ConfigNode& config);

}  // namespace g2dp
