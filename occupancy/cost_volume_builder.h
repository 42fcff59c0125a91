// One planning call's cost volume: occupancy predictor -> O, route-progress map -> R, fused as
// psi_tau = gamma O_tau + (1 - gamma) R (occupancy/cost_volume.h), O optionally widened by a
// safety margin with a linear fall-off first (occupancy/occupancy_margin.h). The builder owns every
// buffer; the volume it returns is reused on the next Build() when no one else still holds it
// (use_count() == 1), so steady-state planning allocates nothing beyond the predictor's and the
// volume's buffers. Its cost and its parts' (occupancy_bench): docs/occupancy.md, "Costs".
//
// Reuse (refresh_calls = k > 1): the prediction made at call A serves the next k - 1 calls B of
// the same scenario as a view, CostVolume::Reframed(F, t_B - t_A) with F = the pose of B's ego in
// A's ego frame (the slices shifted by (t_B - t_A) / slice_dt, the last holding past the
// horizon; occupancy/cost_volume.h). Exact for a static scene; an approximation where agents
// deviate from the prediction made at A or the route-progress map's reference point s_ego moved
// (R is fused at A). A call predicts anew after k calls, when the time goes backwards or past the
// horizon, when the map or route changes, and after Reset().
//
// Deferred values (`deferred`, on by default): with a predictor that can defer (the U-Net: its
// full-resolution stage, OccupancyPredictor::PredictDeferred) and no margin, the volume's blocks
// are predicted and fused when first read (CostVolume::Defer), so a call pays for the blocks its
// plans touch. The values are the ones computed at once, bit for bit.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "occupancy/cost_volume.h"
#include "occupancy/occupancy_predictor.h"
#include "occupancy/route_progress.h"

namespace g2dp {

struct CostVolumeOptions {
  double gamma = 0.95;  // occupancy weight
  RouteProgressOptions route;
  // Calls served by one prediction (1: predict every call). 5 (0.5 s) was chosen on `tune` NR
  // (experiments/ablations/occupancy_refresh.yaml) and kept at the tuned grid defaults: 10 lost
  // 1.39 NR points, measurably, 20 lost 1.15 (refresh_interval.yaml; docs/occupancy.md).
  int refresh_calls = 5;
  // m; > 0 replaces O by max_c' (O(c') - d(c, c') / margin)_+ before the fusion (0: off).
  double margin = 0.0;
  // Predict and fuse each block of the volume when it is first read (exact; see above).
  bool deferred = true;

  template <typename V>
  void Visit(V& v) {
    v("gamma", gamma, "occupancy weight gamma in psi = gamma O + (1 - gamma) R");
    v("route", route, "route-progress map R");
    v("refresh_calls", refresh_calls,
      "calls served by one prediction, reused shifted into the later ego frames (1: predict "
      "every call)");
    v("margin", margin,
      "m of linear fall-off added around occupancy before the fusion, O' = max(O - d / margin) "
      "(0: off)");
    v("deferred", deferred,
      "predict and fuse each block of the volume when first read (same values; U-Net only, "
      "without margin)");
  }
  bool IsValid(std::string* error) const;
};

class CostVolumeBuilder {
 public:
  // The predictor is borrowed and must outlive the builder.
  CostVolumeBuilder(OccupancyPredictor* predictor, CostVolumeOptions options);

  // The cost volume of the call `input`: predicted anew or the last prediction reframed (above).
  std::shared_ptr<const CostVolume> Build(const PlannerInput& input);
  // Forgets the last prediction (a new scenario): the next Build() predicts.
  void Reset() { fresh_valid_ = false; }
  // Predictions made so far (Build() calls that did not reuse one), whether the last Build()
  // reused, and the last prediction's parts in ms (predictor, route map, fusion).
  int predictions() const { return predictions_; }
  bool last_reused() const { return last_reused_; }
  double last_predict_ms() const { return predict_ms_; }
  double last_route_ms() const { return route_ms_; }
  double last_fuse_ms() const { return fuse_ms_; }
  // The O and R of the last prediction, for rendering and diagnostics (a deferred volume is
  // computed in full first).
  const std::vector<float>& last_occupancy() const;
  const std::vector<float>& last_route_map() const { return *route_map_; }
  OccupancyPredictor& predictor() { return *predictor_; }

 private:
  OccupancyPredictor* predictor_;
  CostVolumeOptions options_;
  RouteProgressMap route_progress_;
  // Shared with a deferred volume's source until it is computed; replaced when still held.
  std::shared_ptr<std::vector<float>> occupancy_;
  std::shared_ptr<std::vector<float>> route_map_;
  // Whether the prediction of the last fresh Build() may serve `input`.
  bool CanReuse(const PlannerInput& input) const;

  std::shared_ptr<CostVolume> volume_;  // the last prediction, in its own frame
  bool fresh_valid_ = false;
  int served_ = 0;  // calls served by volume_ so far
  Pose2 fresh_pose_;
  double fresh_time_ = 0.0;
  const void* fresh_map_ = nullptr;
  const void* fresh_route_ = nullptr;
  int predictions_ = 0;
  bool last_reused_ = false;
  double predict_ms_ = 0.0, route_ms_ = 0.0, fuse_ms_ = 0.0;
};

}  // namespace g2dp
