// Guided diffusion planners, one per file experiments/configs/guidance/<name>.yaml (unguided,
// grid, grid_dagger, sparse_oracle, sparse_predicted, and any file added there): per planning call
//
//   PlanningContext (cost volume only when a term reads it, futures, map; shared with a refiner)
//     -> guidance hook (guidance/guidance_strategy.h) -> DiffusionPlanner's sampler.
//
// The file is parsed into typed options once, when the planner is built; nothing on the planning
// path reads YAML.
//
// The planner's config subtree is merged over the file (maps merge key by key, the subtree wins),
// so `g2dp simulate --planner grid planner.guidance.scale=0.8 planner.guidance.window=[6,9]`
// switches scale and window. Files are looked up in $G2DP_GUIDANCE_CONFIG_DIR, else
// experiments/configs/guidance relative to the working directory. The denoiser is
// checkpoints/denoiser_<model> (model g2dp or dagger) unless diffusion.checkpoint or
// diffusion.torchscript names one.
#pragma once

#include <memory>
#include <string>

#include "core/config.h"
#include "core/trajectory.h"
#include "experiments/assembly/open_loop_diagnostics.h"
#include "experiments/assembly/planner_registry.h"
#include "experiments/assembly/planning_context.h"
#include "guidance/energy_context.h"

namespace g2dp {

class DiffusionPlanner;

struct GuidedPlannerOptions {
  std::string model = "g2dp";      // checkpoint family; diffusion.checkpoint defaults to
                                   // checkpoints/denoiser_<model>
  PlanningContextOptions context;  // occupancy, occupancy_options, cost_volume, context, horizon,
                                   // dt: top-level keys of the file, shared with a refiner
  YAML::Node diffusion;            // DiffusionPlannerOptions
  YAML::Node guidance;             // GuidanceOptions
  OpenLoopDiagnosticsOptions diagnostics;

  template <typename V>
  void Visit(V& v) {
    v("model", model,
      "denoiser checkpoint family: checkpoints/denoiser_<model> unless diffusion sets one");
    context.Visit(v);
    v("diffusion", diffusion, "diffusion planner options (sampler, samples, checkpoint)");
    v("guidance", guidance, "guidance strategy options (guidance/guidance_strategy.h)");
    v("diagnostics", diagnostics, "open-loop diagnostics per call (open_loop_diagnostics.h)");
  }
  bool IsValid(std::string* error) const {
    return context.IsValid(error) && diagnostics.IsValid(error);
  }
};

// The denoiser checkpoint of a model family, checkpoints/denoiser_<model>, the output_dir of
// experiments/configs/denoiser.yaml (g2dp) and denoiser_<model>.yaml (e.g. dagger).
std::string DefaultDenoiserCheckpoint(const std::string& model);
// The command that writes `checkpoint` for `model`: `g2dp train denoiser --config
// experiments/configs/denoiser.yaml` for g2dp, denoiser_<model>.yaml otherwise, with an
// output_dir override when `checkpoint` is not the default one.
std::string DenoiserTrainCommand(const std::string& model, const std::string& checkpoint);

// The folder of the named planner files: $G2DP_GUIDANCE_CONFIG_DIR, else
// experiments/configs/guidance relative to the working directory.
std::string GuidanceConfigDir();
// The named file merged with `overrides`; throws ConfigError naming the file when it is missing.
ConfigNode GuidedPlannerConfig(const std::string& name, const ConfigNode& overrides);

// Registers one guided planner per *.yaml file of GuidanceConfigDir(), named after the file (none
// when the folder does not exist).
void RegisterGuidedPlanners(PlannerRegistry& registry);

// One planning call seen with and without guidance, for figures (`g2dp render guidance`).
struct GuidanceSnapshot {
  std::shared_ptr<const CostVolume> cost_volume;  // psi of the call; null without a grid term
  Pose2 ego_pose;                                 // the ego frame (cost volume, gradient)
  Trajectory guided;                              // the plan, global frame
  Trajectory unguided;                            // the same call and noise seed, hook off
  // The strategy's energy E of each plan and dE/d(x, y, heading) at the unguided one (ego frame);
  // NaN and empty when the strategy has no energy (unguided).
  double guided_energy = 0.0;
  double unguided_energy = 0.0;
  TrajectoryGradient unguided_gradient;
};

class GuidedPlanner : public Planner, public CandidateSource, public DiagnosticsSource {
 public:
  // Plans `input` unguided, then guided (both with the call's seed), keeping the cost volume.
  virtual GuidanceSnapshot Snapshot(const PlannerInput& input) = 0;
  // The sampler inside.
  virtual const DiffusionPlanner& diffusion() const = 0;
  // The planning context the guidance reads; a refiner wrapped around this planner reads the
  // same one (experiments/assembly/refined_planner.h).
  virtual std::shared_ptr<PlanningContext> planning_context() const = 0;
};

// A guided planner from an already merged config (GuidedPlannerOptions); `name` is its name.
// Throws ConfigError naming the checkpoint path and the command that trains it when the denoiser
// checkpoint (model.pt + model.yaml) is missing.
std::unique_ptr<GuidedPlanner> MakeGuidedPlanner(const std::string& name, const ConfigNode& config);

}  // namespace g2dp
