// Per-call energy terms from config, shared by every consumer of the energy layer in the
// composition root (the refiners' objective; guided planners may use it for their guidance terms):
//
//   occupancy predictor -> cost volume (only when a term needs one) -> EnergyContext
//     -> WeightedSum of the configured terms (guidance/energy_registry.h).
//
// Config (EnergySetupOptions), e.g. the `refiner.energy` node of `g2dp simulate`:
//
//   energy:
//     occupancy: constant_velocity        # predictor of the cost volume, or none
//     occupancy_options: {unet: {checkpoint: checkpoints/occupancy_unet}}
//     cost_volume: {gamma: 0.95}
//     context: {max_neighbours: 32}
//     terms:
//       - {name: grid, weight: 1.0, options: {aggregation: topk, k: 15}}
//       - {name: drivable_area, weight: 1.0}
//
//   EnergyContextFactory factory(ReadOptions<EnergySetupOptions>(node), node);
//   std::unique_ptr<WeightedSum> energy = factory.MakeEnergy(input);  // null without terms
//
// Honesty: the context sees the scenario log (oracle futures) only when a term asks for it
// (`sparse` with neighbours: oracle); otherwise PlannerInput::scenario is withheld.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/energy.h"
#include "core/planner.h"
#include "guidance/energy_context.h"
#include "guidance/energy_registry.h"
#include "occupancy/cost_volume_builder.h"
#include "occupancy/occupancy_predictor.h"

namespace g2dp {

struct EnergySetupOptions {
  std::string occupancy = "none";  // occupancy predictor (oracle, constant_velocity, unet) or none
  YAML::Node occupancy_options;    // the predictor's own options
  CostVolumeOptions cost_volume;   // psi = gamma O + (1 - gamma) R
  EnergyContextOptions context;    // neighbours and map crop of the context
  YAML::Node terms;                // [{name, weight, options}] (energy_registry.h)
  int horizon = 30;                // future poses of the neighbour futures
  double dt = 0.1;                 // s between them

  template <typename V>
  void Visit(V& v) {
    v("occupancy", occupancy, "occupancy predictor of the cost volume, or none");
    v("occupancy_options", occupancy_options, "the predictor's options");
    v("cost_volume", cost_volume, "cost-volume fusion options");
    v("context", context, "energy-context options (neighbours, map crop)");
    v("terms", terms, "energy terms [{name, weight, options}]");
    v("horizon", horizon, "future poses of the neighbour futures");
    v("dt", dt, "s between neighbour-future poses");
  }
  bool IsValid(std::string* error) const;
};

// Does any term read the logged futures (sparse with neighbours: oracle)?
bool TermsNeedOracle(const std::vector<EnergyTermSpec>& specs);
// Does any term read the cost volume (grid)?
bool TermsNeedCostVolume(const std::vector<EnergyTermSpec>& specs);

// The occupancy predictor `name` built from `options` (throws what the registry throws).
// `options` holds either that predictor's own options ({checkpoint: ...}) or options keyed by
// predictor name ({unet: {checkpoint: ...}, constant_velocity: {...}}); keyed, `name` takes its
// own entry (none: defaults), so that one file serves every predictor and `occupancy=oracle` can be
// chosen on the command line of a file written for the U-Net.
std::unique_ptr<OccupancyPredictor> MakeOccupancyPredictor(const std::string& name,
                                                           const ConfigNode& options);

// One planning call's context and terms. Holds the predictor and the cost-volume builder, so one
// factory serves one worker thread.
class EnergyContextFactory {
 public:
  // `config` is the node the options came from (for error messages and the terms' sources).
  // Throws ConfigError when a term is unknown or a term needs a cost volume and occupancy is none.
  EnergyContextFactory(const EnergySetupOptions& options, const ConfigNode& config);

  // The context for `input`: a cost volume when a term needs one (built by the configured
  // predictor), neighbour futures and the ego-frame map.
  EnergyContext MakeContext(const PlannerInput& input);
  // The weighted sum of the configured terms for `input`; null when no terms are configured.
  std::unique_ptr<WeightedSum> MakeEnergy(const PlannerInput& input);

  bool empty() const { return specs_.empty(); }
  const std::vector<EnergyTermSpec>& specs() const { return specs_; }
  double last_cost_volume_ms() const { return cost_volume_ms_; }

 private:
  EnergyRegistry registry_;
  EnergySetupOptions options_;
  std::vector<EnergyTermSpec> specs_;
  bool uses_oracle_ = false;
  std::unique_ptr<OccupancyPredictor> predictor_;
  std::unique_ptr<CostVolumeBuilder> builder_;
  double cost_volume_ms_ = 0.0;
};

// The factory for `node` (EnergySetupOptions), or null when the node lists no terms.
std::unique_ptr<EnergyContextFactory> MakeEnergyContextFactory(const ConfigNode& node);

}  // namespace g2dp
