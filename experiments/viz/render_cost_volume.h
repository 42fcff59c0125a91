// Figures of the spatio-temporal cost volume: one panel per chosen slice psi_tau, drawn as a
// heatmap over the scenario map in the world frame, with a trajectory overlaid and the ego box at
// the trajectory's pose at time tau * slice_dt (`g2dp render cost-volume`).
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "core/trajectory.h"
#include "experiments/viz/bev_canvas.h"
#include "occupancy/cost_volume.h"

namespace g2dp {

struct RenderCostVolumeOptions {
  std::vector<int> taus = {1, 10, 20, 30};  // slices to draw (clamped to the volume)
  double meters_per_pixel = 0.15;
  double alpha = 0.65;             // heatmap blend weight
  double transparent_below = 0.0;  // cells at or below this cost are not drawn

  template <typename V>
  void Visit(V& v) {
    v("taus", taus, "slices psi_tau to draw");
    v("meters_per_pixel", meters_per_pixel, "panel resolution (m per pixel)");
    v("alpha", alpha, "heatmap blend weight in [0, 1]");
    v("transparent_below", transparent_below, "costs at or below this are not drawn");
  }
  bool IsValid(std::string* error) const;
};

// Where a cost volume in the ego frame `ego` lies on a BevCanvas: cell centres, steps, and rows
// along +y (shared by every figure that draws psi).
GridPlacement CostVolumePlacement(const CostVolume& volume, const Pose2& ego);

// Panels side by side. `volume` is in the ego frame `ego` (global pose of the planning call);
// `trajectory` is global (empty: none); the map and agents come from `scenario` at `frame`.
cv::Mat RenderCostVolume(const Scenario& scenario, int frame, const Pose2& ego,
                         const CostVolume& volume, const Trajectory& trajectory,
                         const RenderCostVolumeOptions& options);

}  // namespace g2dp
