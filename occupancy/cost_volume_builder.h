// One planning call's cost volume: occupancy predictor -> O, route-progress map -> R, fused as
// psi_tau = gamma O_tau + (1 - gamma) R (occupancy/cost_volume.h). The builder owns every buffer;
// the volume it returns is reused on the next Build() when no one else still holds it
// (use_count() == 1), so steady-state planning allocates nothing beyond the predictor's and the
// volume's buffers. Its cost and its parts' (occupancy_bench): docs/occupancy.md, "Costs".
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

  template <typename V>
  void Visit(V& v) {
    v("gamma", gamma, "occupancy weight gamma in psi = gamma O + (1 - gamma) R");
    v("route", route, "route-progress map R");
  }
  bool IsValid(std::string* error) const;
};

class CostVolumeBuilder {
 public:
  // The predictor is borrowed and must outlive the builder.
  CostVolumeBuilder(OccupancyPredictor* predictor, CostVolumeOptions options);

  std::shared_ptr<const CostVolume> Build(const PlannerInput& input);
  // The O and R of the last Build(), for rendering and diagnostics.
  const std::vector<float>& last_occupancy() const { return occupancy_; }
  const std::vector<float>& last_route_map() const { return route_map_; }
  OccupancyPredictor& predictor() { return *predictor_; }

 private:
  OccupancyPredictor* predictor_;
  CostVolumeOptions options_;
  RouteProgressMap route_progress_;
  std::vector<float> occupancy_;
  std::vector<float> route_map_;
  std::shared_ptr<CostVolume> volume_;
};

}  // namespace g2dp
