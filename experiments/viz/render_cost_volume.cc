#include "experiments/viz/render_cost_volume.h"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>

#include "core/config.h"
#include "experiments/viz/bev_canvas.h"
#include "experiments/viz/render_scenario.h"
#include "occupancy/cost_volume_builder.h"
#include "occupancy/log_input.h"
#include "occupancy/occupancy_predictor.h"
#include "scenarios/scenario_io.h"

namespace g2dp {

bool RenderCostVolumeOptions::IsValid(std::string* error) const {
  if (taus.empty()) {
    if (error) *error = "taus must list at least one slice";
    return false;
  }
  if (!(meters_per_pixel > 0.0) || !(alpha >= 0.0 && alpha <= 1.0)) {
    if (error) *error = "meters_per_pixel must be > 0 and alpha in [0, 1]";
    return false;
  }
  return true;
}

GridPlacement CostVolumePlacement(const CostVolume& volume, const Pose2& ego) {
  const GridSpec& g = volume.spec();
  GridPlacement placement;
  placement.frame = ego;
  placement.origin_x = g.CellCenterX(0);
  placement.origin_y = g.CellCenterY(0);
  placement.col_step = g.resolution;
  placement.row_step = g.resolution;  // CostVolume rows run along +y
  return placement;
}

namespace {

void DrawPanel(BevCanvas& canvas, const Scenario& scenario, int frame, const Pose2& ego,
               const CostVolume& volume, int tau, const Trajectory& trajectory,
               const RenderCostVolumeOptions& options) {
  const GridSpec& g = volume.spec();
  DrawScenarioMap(canvas, scenario, frame);
  const GridPlacement placement = CostVolumePlacement(volume, ego);
  HeatmapStyle style;
  style.alpha = options.alpha;
  style.transparent_below = options.transparent_below;
  canvas.DrawHeatmap(volume.slice(tau), g.size_y, g.size_x, placement, style);
  for (const Agent& agent : scenario.agents) {
    if (agent.ValidAt(frame))
      canvas.DrawBox(agent.BoxAt(frame), Color{90, 90, 90}, Color{0, 0, 0}, 0.0);
  }
  const double t = tau * volume.slice_dt();
  if (!trajectory.empty()) {
    std::vector<Vec2> path;
    for (const Pose2& p : trajectory.poses) path.push_back(p.position());
    canvas.DrawPolyline(path, Color{255, 255, 255}, 3);
    canvas.DrawPolyline(path, Color{20, 20, 20}, 1);
    const Pose2 at = trajectory.PoseAtTime(trajectory.start_time + t);
    canvas.DrawBox(scenario.ego_vehicle.BoxAt(at), Color{255, 255, 255}, Color{0, 0, 0}, 0.3, 2);
  }
  canvas.DrawBox(scenario.ego_vehicle.BoxAt(ego), Color{40, 90, 200}, Color{0, 0, 0}, 0.8);
  canvas.DrawColorBar(style, "psi");
  canvas.DrawScaleBar();
  std::ostringstream title;
  title << scenario.id << "  frame " << frame << "  tau " << tau << " (t = " << t << " s)";
  canvas.DrawTextAtPixel({8, 18}, title.str(), Color{0, 0, 0}, 0.5, true);
}

}  // namespace

cv::Mat RenderCostVolume(const Scenario& scenario, int frame, const Pose2& ego,
                         const CostVolume& volume, const Trajectory& trajectory,
                         const RenderCostVolumeOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("RenderCostVolumeOptions: " + error);
  const GridSpec& g = volume.spec();
  BevCanvas::Options view;
  view.center = ToGlobal(ego, Vec2(g.origin_x + 0.5 * g.size_x * g.resolution,
                                   g.origin_y + 0.5 * g.size_y * g.resolution));
  view.width_m = view.height_m = std::max(g.size_x, g.size_y) * g.resolution;
  view.meters_per_pixel = options.meters_per_pixel;
  std::vector<cv::Mat> panels;
  for (int tau : options.taus) {
    BevCanvas canvas(view);
    DrawPanel(canvas, scenario, frame, ego, volume, std::clamp(tau, 1, volume.num_slices()),
              trajectory, options);
    panels.push_back(canvas.image().clone());
  }
  cv::Mat out;
  cv::hconcat(panels, out);
  return out;
}

}  // namespace g2dp
