// The `diffusion` planner: PlannerInput -> scene features -> DPM-Solver++ samples (guided through
// an optional SamplerHook) -> Trajectory in the global frame.
//
//   DiffusionPlanner planner(options, std::make_unique<NetworkDenoiser>(net));
//   planner.Reset(scenario);
//   Trajectory plan = planner.Plan(input, &report);
//
// The noise seed of each call is DeriveSeed(options.seed, scenario id, frame). With S > 1
// samples, `select` picks one: first, lowest_energy (the hook's last energies; first when
// unguided) or medoid (least summed squared distance to the other samples).
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "core/config.h"
#include "core/planner.h"
#include "core/registry.h"
#include "diffusion/denoiser.h"
#include "diffusion/dpm_solver.h"
#include "diffusion/features.h"

namespace g2dp {

struct DiffusionPlannerOptions {
  std::string checkpoint;   // directory with model.pt + model.yaml (built-in network)
  std::string torchscript;  // or an external TorchScript denoiser (docs/denoiser_contract.md)
  FeatureOptions features;  // feature layout of the TorchScript model (a checkpoint has its own)
  DpmSolverOptions sampler;
  int num_samples = 1;
  int seed = 0;
  std::string select = "first";
  int threads = 1;  // LibTorch intra-op threads set on construction (0 = leave as is)

  template <typename V>
  void Visit(V& v) {
    v("checkpoint", checkpoint, "denoiser checkpoint directory (model.pt, model.yaml)");
    v("torchscript", torchscript, "external TorchScript denoiser file, instead of checkpoint");
    v("features", features, "feature layout for a TorchScript denoiser");
    v("sampler", sampler, "DPM-Solver++ settings");
    v("num_samples", num_samples, "candidates S sampled per call");
    v("seed", seed, "base seed; per call DeriveSeed(seed, scenario id, frame)");
    v("select", select, "candidate choice: first | lowest_energy | medoid");
    v("threads", threads, "LibTorch intra-op threads (0 = unchanged)");
  }
  bool IsValid(std::string* error) const;
};

// Returns the hook for one planning call (owned by the caller; nullptr = unguided).
using HookProvider = std::function<SamplerHook*(const PlannerInput& input)>;

class DiffusionPlanner : public Planner {
 public:
  DiffusionPlanner(const DiffusionPlannerOptions& options, std::unique_ptr<SceneDenoiser> denoiser);
  // Loads the checkpoint or TorchScript model the options name (std::runtime_error if neither).
  static std::unique_ptr<DiffusionPlanner> FromOptions(const DiffusionPlannerOptions& options);

  std::string_view name() const override { return "diffusion"; }
  void Reset(const Scenario& scenario) override { scenario_id_ = scenario.id; }
  Trajectory Plan(const PlannerInput& input, PlannerReport* report = nullptr) override;

  void SetHookProvider(HookProvider provider) { hook_provider_ = std::move(provider); }

  struct Timings {
    double features_ms = 0.0, sampling_ms = 0.0, conversion_ms = 0.0;
  };
  const Timings& last_timings() const { return timings_; }
  const SampleResult& last_result() const { return result_; }
  int last_selected() const { return selected_; }
  // Sample s of the last call as a trajectory in the global frame.
  Trajectory Candidate(int s, const PlannerInput& input) const;

 private:
  int Select() const;

  DiffusionPlannerOptions options_;
  std::unique_ptr<SceneDenoiser> denoiser_;
  FeatureBuilder features_;
  DpmSolverSampler sampler_;
  HookProvider hook_provider_;
  std::string scenario_id_;
  SampleResult result_;
  Timings timings_;
  int selected_ = 0;
  EgoCentricStates states_;
};

// Builds a DiffusionPlanner from its config subtree (DiffusionPlannerOptions).
std::unique_ptr<Planner> MakeDiffusionPlanner(const ConfigNode& config);
// Registers planner "diffusion" (the type is experiments/planner_registry.h's PlannerRegistry).
void RegisterDiffusionPlanners(Registry<Planner, const ConfigNode&>& registry);

}  // namespace g2dp
