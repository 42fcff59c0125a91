// The `diffusion` planner: PlannerInput -> scene features -> DPM-Solver++ samples (guided through
// an optional SamplerHook) -> Trajectory in the global frame.
//
//   DiffusionPlanner planner(options, std::make_unique<NetworkDenoiser>(net));
//   planner.Reset(scenario);
//   Trajectory plan = planner.Plan(input, &report);
//
// The noise seed of each call is DeriveSeed(options.seed, scenario id, frame) (noise: per_call),
// or DeriveSeed(options.seed, scenario id, 0) for every call of a scenario (noise: per_scenario):
// the sampler is an ODE solver, so with shared noise the plan moves only as the scene does.
// warm_start.t > 0 starts each call after the first of a scenario from the previous call's plan,
// advanced to the current time and moved into the current ego frame (WarmStartPrior), noised to
// diffusion time t (dpm_solver.h), and solved from there. With S > 1
// samples, `select` picks one: first, lowest_energy (the hook's energy of each final sample;
// first when unguided; with guidance scale 0 this is selection by the energy without gradient
// steps) or medoid (least summed squared distance to the other samples).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/config.h"
#include "core/planner.h"
#include "core/registry.h"
#include "core/trajectory.h"
#include "diffusion/denoiser.h"
#include "diffusion/dpm_solver.h"
#include "diffusion/features.h"

namespace g2dp {

struct PathHeadingOptions {
  int stencil = 2;          // poses each side of the chord
  double min_speed = 5.0;   // m/s; chord speeds below keep the sampled heading
  double full_speed = 8.0;  // m/s; chord speeds above take the path's direction

  template <typename V>
  void Visit(V& v) {
    v("stencil", stencil, "poses each side of the chord that gives a pose's direction");
    v("min_speed", min_speed, "m/s; below, the sampled heading stays");
    v("full_speed", full_speed, "m/s; above, the heading is the path's direction");
  }
  bool IsValid(std::string* error) const;
};

struct WarmStartOptions {
  double t = 0.0;     // diffusion time the previous plan is noised to (0: off, 1: pure noise)
  int num_steps = 0;  // solver steps from t (0: the sampler's num_steps)

  template <typename V>
  void Visit(V& v) {
    v("t", t, "diffusion time the previous plan is noised to (0 = off)");
    v("num_steps", num_steps, "solver steps from t (0 = sampler.num_steps)");
  }
  bool IsValid(std::string* error) const;
};

struct DiffusionPlannerOptions {
  std::string checkpoint;   // directory with model.pt + model.yaml (built-in network)
  std::string torchscript;  // or an external TorchScript denoiser (docs/denoiser_contract.md)
  FeatureOptions features;  // feature layout of the TorchScript model (a checkpoint has its own)
  DpmSolverOptions sampler;
  int num_samples = 1;
  int seed = 0;
  std::string noise = "per_call";  // per_call | per_scenario
  WarmStartOptions warm_start;
  std::string select = "first";
  int threads = 1;  // LibTorch intra-op threads set on construction (0 = leave as is)
  // Headings of the output poses: "path" (blended towards the direction of travel of the sampled
  // positions, see HeadingsAlongPath) or "model" (the sampled cos / sin, as Diffusion Planner
  // outputs them). docs/diffusion.md has the closed-loop comparison.
  std::string heading = "path";
  PathHeadingOptions path_heading;
  // false: a pose that would move backwards along the previous pose's heading holds the previous
  // position instead (HoldInsteadOfReversing); the benchmark has no manoeuvre that reverses.
  bool allow_reverse = false;
  // > 0: the plan is re-timed along its path to start at the ego's speed, blended back to its own
  // speed profile over this many poses (AnchorStartSpeed); 0: the sampled timing.
  int anchor_speed_poses = 0;
  // > 0: lambda of the second-difference penalty that smooths the sampled poses over time
  // (SmoothPlanPoses, diffusion/plan_smoothing.h: the speed jumps at the DiT's token boundaries);
  // 0: the sample as decoded.
  double plan_smoothing = 0.0;
  // > 0: the plan is re-timed along its path so that its speed rises by at most this many m/s^2
  // from the ego's (CapSpeedUp); slowing down is left as sampled. 0: the sampled timing.
  double max_speed_up = 0.0;

  template <typename V>
  void Visit(V& v) {
    v("checkpoint", checkpoint, "denoiser checkpoint directory (model.pt, model.yaml)");
    v("torchscript", torchscript, "external TorchScript denoiser file, instead of checkpoint");
    v("features", features, "feature layout for a TorchScript denoiser");
    v("sampler", sampler, "DPM-Solver++ settings");
    v("num_samples", num_samples, "candidates S sampled per call");
    v("seed", seed, "base seed; per call DeriveSeed(seed, scenario id, frame)");
    v("noise", noise, "initial noise: per_call (new every call) | per_scenario (shared)");
    v("warm_start", warm_start, "start from the previous plan noised to t");
    v("select", select,
      "candidate choice: first | lowest_energy | medoid | consistent (closest to the previous "
      "plan; medoid on a scenario's first call)");
    v("threads", threads, "LibTorch intra-op threads (0 = unchanged)");
    v("heading", heading, "output headings: model (sampled cos / sin) | path (from positions)");
    v("path_heading", path_heading, "heading=path: stencil and blend speeds");
    v("allow_reverse", allow_reverse, "false: backward steps of the sample hold position");
    v("anchor_speed_poses", anchor_speed_poses,
      "re-time the plan to start at the ego's speed, blending over this many poses (0 = off)");
    v("plan_smoothing", plan_smoothing,
      "lambda of the temporal smoothing of the sampled poses (0 = off)");
    v("max_speed_up", max_speed_up,
      "largest rise of the plan's speed from the ego's, m/s^2; the plan is re-timed (0 = off)");
  }
  bool IsValid(std::string* error) const;
};

// Headings of poses 1..T blended towards the direction of travel of the sampled positions:
//   c_k = p_{min(k+h, T)} - p_{max(k-h, 0)},  u_k = |c_k| / ((min(k+h, T) - max(k-h, 0)) dt),
//   w_k = clamp((u_k - min_speed) / (full_speed - min_speed), 0, 1),
//   (cos, sin)_k <- normalise((1 - w_k) (cos, sin)_k + w_k c_k / |c_k|).
// Pose 0 (the current ego pose) keeps its heading. A tracker that, like nuPlan's LQR, takes its
// curvature from heading differences then follows the sampled path where the sample moves fast
// enough for its positions to define a direction; at a crawl the sampled headings stay.
void HeadingsAlongPath(EgoCentricStates* states, const PathHeadingOptions& options, double dt);

// For k = 1..T: if (p_k - p_{k-1}) . (cos, sin)(theta_{k-1}) < 0, pose k takes pose k-1's
// position and heading, so the plan stops where the sample would back up. At a standstill the
// shipped denoiser samples the first poses up to ~0.2 m behind the ego, which nuPlan's LQR
// tracks as a steady reverse at -0.2 m/s into the queue behind (val stationary_in_traffic).
void HoldInsteadOfReversing(EgoCentricStates* states);

// Re-times poses 1..T along the plan's own path so that it starts at the ego's speed v0. With the
// path's arc length s_k (s_0 = 0) and speed v_k = (s_k - s_{k-1}) / dt, the new speed is
//   u_k = max(0, v_k + (v0 - v_1) w((k - 1) / B)),  w(x) = 1 - (10 x^3 - 15 x^4 + 6 x^5) on
//   [0, 1), 0 beyond,
// so u_1 = v0 and u_k = v_k from k = B + 1 on; pose k moves to arc length sigma_k = dt sum_{j<=k}
// u_j of the path (past its end, along its last segment), its (cos, sin) interpolated alike. The
// path keeps its shape; only the timing changes. B = blend_poses < 1 leaves the plan as it is.
void AnchorStartSpeed(EgoCentricStates* states, double ego_speed, int blend_poses, double dt);

// Re-times poses 1..T along the plan's own path so that its speed never rises faster than
// a_max = max_acceleration from the ego's speed v0: with the path's arc lengths s_k and speeds
// v_k = (s_k - s_{k-1}) / dt,
//   u_0 = v0,  u_k = min(v_k, max(u_{k-1}, 0) + a_max dt),
// and pose k moves to arc length sigma_k = dt sum_{j<=k} u_j <= s_k (AnchorStartSpeed's
// interpolation). Where the sample slows down, or speeds up gently, it is kept; where it asks for
// more than a_max (the recorded suites: plans 3-4 m/s above the ego's speed, samples that jump
// from standing to 20-30 m/s; docs/recorded_data.md) it lags behind along the same path.
// a_max <= 0 leaves the plan as it is.
void CapSpeedUp(EgoCentricStates* states, double ego_speed, double max_acceleration, double dt);

// The previous plan as a warm-start prior: its poses at times `time` + k dt (k = 0 .. P - 1;
// past its end extrapolated at its last step's velocity), as normalised (x, y, cos, sin) rows in
// the frame `origin`, row-major. Empty when `time` is before the plan's start or past its end.
std::vector<double> WarmStartPrior(const Trajectory& previous, const Pose2& origin, double time,
                                   int num_poses, double dt);

// Mean distance between the positions of poses 1..T of `candidate` and `previous` at the same
// times, over the times inside `previous` (0 when none are).
double DistanceToPlan(const Trajectory& candidate, const Trajectory& previous);

// Returns the hook for one planning call (owned by the caller; nullptr = unguided).
using HookProvider = std::function<SamplerHook*(const PlannerInput& input)>;

class DiffusionPlanner : public Planner, public CandidateSource {
 public:
  DiffusionPlanner(const DiffusionPlannerOptions& options, std::unique_ptr<SceneDenoiser> denoiser);
  // Loads the checkpoint or TorchScript model the options name (std::runtime_error if neither).
  static std::unique_ptr<DiffusionPlanner> FromOptions(const DiffusionPlannerOptions& options);

  std::string_view name() const override { return "diffusion"; }
  void Reset(const Scenario& scenario) override {
    scenario_id_ = scenario.id;
    previous_plan_ = Trajectory{};
  }
  Trajectory Plan(const PlannerInput& input, PlannerReport* report = nullptr) override;

  void SetHookProvider(HookProvider provider) { hook_provider_ = std::move(provider); }
  // Records the sampler's trace of every later call into `trace` (cleared per call; null: off).
  void set_trace(SamplerTrace* trace) { trace_ = trace; }

  struct Timings {
    double features_ms = 0.0, sampling_ms = 0.0, conversion_ms = 0.0;
  };
  const Timings& last_timings() const { return timings_; }
  const SampleResult& last_result() const { return result_; }
  // The plan the next call warm-starts from (this scenario's last plan; empty: none), to plan a
  // probe call (e.g. the same call unguided) without moving the warm start.
  const Trajectory& warm_start_plan() const { return previous_plan_; }
  void set_warm_start_plan(Trajectory plan) { previous_plan_ = std::move(plan); }
  int last_selected() const { return selected_; }
  // Sample s of the last call as a trajectory in the global frame.
  Trajectory Candidate(int s, const PlannerInput& input) const;
  // All S samples of the last call (global frame); empty when they were not finite.
  std::vector<Trajectory> LastCandidates(const PlannerInput& input) const override;

 private:
  // The candidate to return: options_.select's rule over the last call's samples.
  int Select(const PlannerInput& input) const;
  // The sample whose positions lie closest to the previous plan's at the same times
  // (DistanceToPlan).
  int ClosestToPrevious(const PlannerInput& input) const;
  // The seed and warm-start prior of this call (request->prior points into prior_).
  void PrepareRequest(const PlannerInput& input, SampleRequest* request);
  // result_.energies <- the hook's energy of each final sample (kept as is when not finite).
  void ScoreFinalSamples(SamplerHook& hook, const SampleRequest& request, int num_steps);

  DiffusionPlannerOptions options_;
  std::unique_ptr<SceneDenoiser> denoiser_;
  FeatureBuilder features_;
  DpmSolverSampler sampler_;
  std::unique_ptr<DpmSolverSampler> warm_sampler_;  // from warm_start.t (null: off)
  Trajectory previous_plan_;                        // this scenario's last plan (warm start)
  std::vector<double> prior_;
  HookProvider hook_provider_;
  SamplerTrace* trace_ = nullptr;
  std::string scenario_id_;
  SampleResult result_;
  Timings timings_;
  int selected_ = 0;
  EgoCentricStates states_;
  std::vector<double> grad_scratch_;
};

// Builds a DiffusionPlanner from its config subtree (DiffusionPlannerOptions).
std::unique_ptr<Planner> MakeDiffusionPlanner(const ConfigNode& config);
// Registers planner "diffusion" (the type is experiments/assembly/planner_registry.h's
// PlannerRegistry).
void RegisterDiffusionPlanners(Registry<Planner, const ConfigNode&>& registry);

}  // namespace g2dp
