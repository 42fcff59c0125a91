// The guidance figure (see render_guidance.h).
#include "experiments/viz/render_guidance.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>

#include "experiments/viz/bev_canvas.h"
#include "experiments/viz/render_cost_volume.h"
#include "experiments/viz/render_scenario.h"
#include "occupancy/cost_volume.h"
#include "occupancy/log_input.h"
#include "scenarios/scenario_io.h"

namespace g2dp {

bool RenderGuidanceOptions::IsValid(std::string* error) const {
  if (tau < 0 || !(view_m > 0.0) || !(meters_per_pixel > 0.0) || !(arrow_scale >= 0.0) ||
      !(alpha >= 0.0 && alpha <= 1.0)) {
    if (error) {
      *error = "need tau >= 0, view_m > 0, meters_per_pixel > 0, arrow_scale >= 0, alpha in [0, 1]";
    }
    return false;
  }
  return true;
}

std::vector<float> MaxOverTau(const CostVolume& volume) {
  const int cells = volume.spec().cells();
  std::vector<float> out(volume.slice(1), volume.slice(1) + cells);
  for (int tau = 2; tau <= volume.num_slices(); ++tau) {
    const float* slice = volume.slice(tau);
    for (int c = 0; c < cells; ++c) out[c] = std::max(out[c], slice[c]);
  }
  return out;
}

namespace {

const Color kUnguided{40, 110, 230};
const Color kGuided{220, 30, 30};
const Color kArrow{250, 160, 0};
const Color kInk{0, 0, 0};

void DrawHeat(BevCanvas& canvas, const CostVolume& volume, const Pose2& ego,
              const RenderGuidanceOptions& options) {
  const GridSpec& g = volume.spec();
  const GridPlacement placement = CostVolumePlacement(volume, ego);
  HeatmapStyle style;
  style.alpha = options.alpha;
  style.transparent_below = 0.0;
  if (options.tau == 0) {
    const std::vector<float> max = MaxOverTau(volume);
    canvas.DrawHeatmap(max.data(), g.size_y, g.size_x, placement, style);
    canvas.DrawColorBar(style, "max psi");
  } else {
    const int tau = std::min(options.tau, volume.num_slices());
    canvas.DrawHeatmap(volume.slice(tau), g.size_y, g.size_x, placement, style);
    canvas.DrawColorBar(style, "psi_" + std::to_string(tau));
  }
}

void DrawPlan(BevCanvas& canvas, const Scenario& scenario, const Trajectory& plan, Color color,
              double dash_m, double t) {
  if (plan.empty()) return;
  std::vector<Vec2> path;
  for (const Pose2& p : plan.poses) path.push_back(p.position());
  if (dash_m <= 0.0) canvas.DrawPolyline(path, Color{255, 255, 255}, 4);  // halo, solid only
  canvas.DrawPolyline(path, color, 2, dash_m);
  for (const Pose2& p : plan.poses) canvas.DrawCircle(p.position(), 2.0, color);
  const Pose2 at = plan.PoseAtTime(plan.start_time + t);
  canvas.DrawBox(scenario.ego_vehicle.BoxAt(at), color, color, 0.15, 2);
}

// -dE/d(x, y) at the unguided poses, rotated from the ego frame into the world.
void DrawGradient(BevCanvas& canvas, const GuidanceSnapshot& snapshot, double scale) {
  const TrajectoryGradient& grad = snapshot.unguided_gradient;
  const double c = std::cos(snapshot.ego_pose.heading), s = std::sin(snapshot.ego_pose.heading);
  for (int k = 1; k < std::min<int>(grad.rows(), snapshot.unguided.size()); ++k) {
    const Vec2 push(-(c * grad(k, 0) - s * grad(k, 1)), -(s * grad(k, 0) + c * grad(k, 1)));
    double length = scale * push.norm();
    if (!(length > 0.05)) continue;
    length = std::min(length, 3.0);
    const Vec2 from = snapshot.unguided.poses[k].position();
    canvas.DrawArrow(from, from + push.normalized() * length, kArrow, 2);
  }
}

}  // namespace

cv::Mat RenderGuidance(const Scenario& scenario, int frame, const GuidanceSnapshot& snapshot,
                       const std::string& title, const RenderGuidanceOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("RenderGuidanceOptions: " + error);
  const Pose2& ego = snapshot.ego_pose;
  BevCanvas::Options view;
  view.center = ToGlobal(ego, Vec2(15.0, 0.0));
  view.width_m = view.height_m = options.view_m;
  view.meters_per_pixel = options.meters_per_pixel;
  BevCanvas canvas(view);
  DrawScenarioMap(canvas, scenario, frame);
  if (snapshot.cost_volume) DrawHeat(canvas, *snapshot.cost_volume, ego, options);
  for (const Agent& agent : scenario.agents) {
    if (agent.ValidAt(frame)) canvas.DrawBox(agent.BoxAt(frame), Color{90, 90, 90}, kInk, 0.0);
  }
  const double slice_dt = snapshot.cost_volume ? snapshot.cost_volume->slice_dt() : 0.1;
  const double t = (options.tau == 0 ? 20 : options.tau) * slice_dt;
  // The guided plan (solid) first, the unguided one (dashed) over it: where guidance barely
  // moves the sample both stay visible, red in the dashes' gaps.
  DrawPlan(canvas, scenario, snapshot.guided, kGuided, 0.0, t);
  DrawPlan(canvas, scenario, snapshot.unguided, kUnguided, 1.0, t);
  DrawGradient(canvas, snapshot, options.arrow_scale);
  canvas.DrawBox(scenario.ego_vehicle.BoxAt(ego), Color{40, 90, 200}, kInk, 0.8);
  canvas.DrawScaleBar();
  std::ostringstream text;
  text.precision(3);
  text << title << "  " << scenario.id << "  frame " << frame << "  E unguided "
       << snapshot.unguided_energy << "  E guided " << snapshot.guided_energy;
  canvas.DrawTextAtPixel({8, 18}, text.str(), kInk, 0.5, true);
  canvas.DrawTextAtPixel({8, 40}, "dashed blue: unguided   red: guided   orange: -grad E", kInk,
                         0.45, true);
  return canvas.image().clone();
}

}  // namespace g2dp
