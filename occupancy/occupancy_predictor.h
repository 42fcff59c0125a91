// Occupancy predictors: O_tau(u, v) in [0, 1], the probability that cell (u, v) of the ego-centric
// grid is covered by some agent's footprint at time tau * slice_dt after the planning call,
// tau = 1..num_slices. One interface for the learned U-Net and the baselines, registered by name:
//
//   OccupancyPredictorRegistry registry;
//   RegisterBuiltinOccupancyPredictors(registry);   // oracle, constant_velocity, unet
//   auto predictor = registry.Create("constant_velocity", config_node);
//   predictor->Predict(input, &occupancy);           // num_slices * cells floats, CostVolume
//   layout
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/config.h"
#include "core/planner.h"
#include "core/registry.h"
#include "occupancy/cost_volume.h"

namespace g2dp {

// Grid and time axis shared by every predictor's options.
struct OccupancyGridOptions {
  GridSpec grid;
  int num_slices = 30;    // T_occ
  double slice_dt = 0.1;  // s between slices

  template <typename V>
  void Visit(V& v) {
    v("grid", grid, "ego-centric grid of the predicted slices");
    v("num_slices", num_slices, "T_occ: number of future slices");
    v("slice_dt", slice_dt, "seconds between slices (slice tau is at tau * slice_dt)");
  }
  bool IsValid(std::string* error) const;
};

// A prediction computed block by block when read (OccupancyPredictor::PredictDeferred): O of the
// block's slices and cells, each value the one Predict() would give.
class DeferredOccupancy {
 public:
  virtual ~DeferredOccupancy() = default;
  // Writes O of `block` into `occupancy` (num_slices * cells values, CostVolume layout); nothing
  // outside the block.
  virtual void Compute(const CellBlock& block, float* occupancy) = 0;
};

class OccupancyPredictor {
 public:
  virtual ~OccupancyPredictor() = default;
  virtual std::string_view name() const = 0;
  virtual const OccupancyGridOptions& grid_options() const = 0;
  const GridSpec& grid() const { return grid_options().grid; }
  int num_slices() const { return grid_options().num_slices; }
  double slice_dt() const { return grid_options().slice_dt; }

  // O_tau for tau = 1..num_slices into *occupancy (num_slices * cells values, laid out as
  // CostVolume data, each in [0, 1]). The buffer is resized on first use and reused afterwards.
  // A predictor keeps scratch state: use one instance per worker thread.
  virtual void Predict(const PlannerInput& input, std::vector<float>* occupancy) = 0;
  // The same prediction, its values left to be computed where they are read (a deferred cost
  // volume, occupancy/cost_volume.h); null where this predictor computes everything at once (the
  // default). The result stays valid after later calls of Predict or PredictDeferred.
  virtual std::unique_ptr<DeferredOccupancy> PredictDeferred(const PlannerInput& input) {
    (void)input;
    return nullptr;
  }
};

using OccupancyPredictorRegistry = Registry<OccupancyPredictor, const ConfigNode&>;

// Registers `oracle`, `constant_velocity` and `unet`. Each factory reads its Options from the
// node (unknown keys are errors).
void RegisterBuiltinOccupancyPredictors(OccupancyPredictorRegistry& registry);

}  // namespace g2dp
