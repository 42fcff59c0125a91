// One planning call's context, built once and shared: the guidance strategy and the refiner of an
// assembled planner receive the same EnergyContext instance, with the predictor's output (the
// cost volume), the neighbour futures and the ego-frame map. Its configuration lives in one place
// of the planner file (a guided planner's top level; for a planner without one, the refiner's
// `energy` node):
//
//   occupancy: unet                                   # predictor of the cost volume, or none
//   occupancy_options: {unet: {checkpoint: checkpoints/occupancy_unet}}
//   cost_volume: {gamma: 0.95, refresh_calls: 5}      # psi = gamma O + (1 - gamma) R, one
//                                                     # prediction per refresh_calls calls
//   context: {max_neighbours: 32}                     # neighbours and map crop
//
// Every consumer declares what it reads (ContextNeeds, from its terms) with Require() when the
// planner is assembled; a call builds only that: no predictor runs unless a term reads the cost
// volume, and the log (oracle futures) is read only when a term asks for it.
//
//   auto context = std::make_shared<PlanningContext>(options, node);
//   context->Require(guidance->needs(), "guidance");
//   context->Require(NeedsOf(refiner_terms), "refiner.energy.terms");
//   const EnergyContext& ctx = context->For(input);  // built once per call, then reused
#pragma once

#include <memory>
#include <string>

#include "core/config.h"
#include "core/planner.h"
#include "guidance/energy_context.h"
#include "occupancy/cost_volume_builder.h"
#include "occupancy/occupancy_predictor.h"

namespace g2dp {

struct PlanningContextOptions {
  std::string occupancy = "none";  // occupancy predictor (oracle, constant_velocity, unet) or none
  YAML::Node occupancy_options;    // the predictor's own options, or keyed by predictor name
  CostVolumeOptions cost_volume;   // psi = gamma O + (1 - gamma) R
  EnergyContextOptions context;    // neighbours and map crop
  int horizon = 30;                // future poses of the neighbour futures (the model's)
  double dt = 0.1;                 // s between them

  template <typename V>
  void Visit(V& v) {
    v("occupancy", occupancy, "occupancy predictor of the cost volume, or none");
    v("occupancy_options", occupancy_options, "the predictor's options");
    v("cost_volume", cost_volume, "cost-volume fusion options");
    v("context", context, "energy-context options (neighbours, map crop)");
    v("horizon", horizon, "future poses per trajectory (the model's)");
    v("dt", dt, "s between trajectory poses (the model's)");
  }
  bool IsValid(std::string* error) const;
};

// The occupancy predictor `name` built from `options` (throws what the registry throws).
// `options` holds either that predictor's own options ({checkpoint: ...}) or options keyed by
// predictor name ({unet: {checkpoint: ...}, constant_velocity: {...}}); keyed, `name` takes its
// own entry (none: defaults), so that one file serves every predictor and `occupancy=oracle` can be
// chosen on the command line of a file written for the U-Net.
std::unique_ptr<OccupancyPredictor> MakeOccupancyPredictor(const std::string& name,
                                                           const ConfigNode& options);

// Builds and caches the EnergyContext of the current planning call. One instance serves one
// worker thread (it owns the predictor and the cost-volume buffers).
class PlanningContext {
 public:
  // `config` is the node the options came from (error messages name its fields).
  PlanningContext(const PlanningContextOptions& options, const ConfigNode& config);

  // Adds what `consumer` (named in errors, e.g. "guidance.terms") reads. Throws ConfigError when
  // it reads the cost volume and occupancy is none. Creates the predictor on the first need.
  void Require(const ContextNeeds& needs, const std::string& consumer);

  // The context of the call `input`: built at the first request with this input (its address,
  // frame, time and ego pose), returned as is to every later request of the same call, and
  // rebuilt for a new call (which releases the previous cost volume for reuse).
  const EnergyContext& For(const PlannerInput& input);
  // Forgets the cached context (a new scenario; Snapshot-style replans of one input keep it).
  void Reset();

  const ContextNeeds& needs() const { return needs_; }
  const PlanningContextOptions& options() const { return options_; }
  // Contexts built and occupancy predictions made so far (fewer than the contexts with a cost
  // volume when cost_volume.refresh_calls > 1 reuses predictions).
  int builds() const { return builds_; }
  int predictions() const { return predictions_; }
  double last_cost_volume_ms() const { return cost_volume_ms_; }
  double last_context_ms() const { return context_ms_; }
  // The builder of the cost volume (null when no consumer reads one), for renders.
  const CostVolumeBuilder* cost_volume_builder() const { return builder_.get(); }

 private:
  struct CallKey {
    const PlannerInput* input = nullptr;
    int frame = -1;
    double time = 0.0;
    Pose2 ego;
    bool operator==(const CallKey& other) const;
  };

  PlanningContextOptions options_;
  ConfigNode config_;
  ContextNeeds needs_;
  std::unique_ptr<OccupancyPredictor> predictor_;
  std::unique_ptr<CostVolumeBuilder> builder_;
  bool cached_ = false;
  CallKey key_;
  EnergyContext context_;
  int builds_ = 0, predictions_ = 0;
  double cost_volume_ms_ = 0.0, context_ms_ = 0.0;
};

}  // namespace g2dp
