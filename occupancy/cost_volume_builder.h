// One planning call's cost volume: occupancy predictor -> O, route-progress map -> R, fused as
// psi_tau = gamma O_tau + (1 - gamma) R (occupancy/cost_volume.h). The builder owns every buffer;
// the volume it returns is reused on the next Build() when no one else still holds it
// (use_count() == 1), so steady-state planning allocates nothing beyond the predictor's and the
// volume's buffers. Measured (occupancy_bench, CPU time, loaded 2-core machine): Build() with the
// constant-velocity predictor 5.0 ms at 200 x 200 x 30 (predictor 3.3, route map 0.65, fusion
// 0.24) and 34 ms at 400 x 400 x 30; CostVolume::Query 78 ns.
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
