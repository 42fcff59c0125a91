#include "experiments/render_cost_volume.h"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>

#include "core/config.h"
#include "experiments/bev_canvas.h"
#include "experiments/commands.h"
#include "experiments/render_scenario.h"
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

namespace {

struct RenderCostVolumeArgs {
  std::string scenario;
  std::string out;
  int frame = -1;
  std::string predictor = "constant_velocity";
  std::string predictor_config;
  double gamma = 0.95;
  std::vector<int> taus = {1, 10, 20, 30};
};

void RunRenderCostVolume(const RenderCostVolumeArgs& args) {
  const Scenario scenario = ReadScenario(args.scenario);
  const int frame = args.frame < 0 ? scenario.start_frame() : args.frame;
  OccupancyPredictorRegistry registry("occupancy predictor");
  RegisterBuiltinOccupancyPredictors(registry);
  const ConfigNode node =
      args.predictor_config.empty() ? ConfigNode() : ConfigNode::FromFile(args.predictor_config);
  auto predictor = registry.Create(args.predictor, node);
  CostVolumeOptions options;
  options.gamma = args.gamma;
  CostVolumeBuilder builder(predictor.get(), options);
  const PlannerInput input = LogPlannerInput(scenario, frame);
  const auto volume = builder.Build(input);
  Trajectory expert;
  expert.dt = scenario.dt;
  expert.start_time = scenario.TimeOf(frame);
  const int horizon =
      static_cast<int>(std::lround(volume->num_slices() * volume->slice_dt() / scenario.dt));
  for (int f = frame;
       f <= std::min(frame + horizon, static_cast<int>(scenario.expert_log.size()) - 1); ++f) {
    expert.poses.push_back(scenario.expert_log[f].pose);
  }
  RenderCostVolumeOptions render;
  render.taus = args.taus;
  const cv::Mat image = RenderCostVolume(scenario, frame, input.ego.pose, *volume, expert, render);
  const std::filesystem::path out(args.out);
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  if (!cv::imwrite(args.out, image)) throw std::runtime_error("cannot write '" + args.out + "'");
  std::cout << "wrote " << args.out << " (" << args.predictor << ", frame " << frame << ")\n";
}

}  // namespace

void AddRenderCostVolumeCommand(CLI::App& app) {
  CLI::App* group = GroupCommand(app, "render", "Draw simulation logs and other results");
  CLI::App* cmd =
      group->add_subcommand("cost-volume", "Cost-volume slices psi_tau with a trajectory");
  auto args = std::make_shared<RenderCostVolumeArgs>();
  cmd->add_option("--scenario", args->scenario, "scenario file")->required();
  cmd->add_option("--out", args->out, "PNG to write")->required();
  cmd->add_option("--frame", args->frame, "scenario frame (-1 = start frame)");
  cmd->add_option("--predictor", args->predictor,
                  "occupancy predictor (oracle, constant_velocity, unet)");
  cmd->add_option("--predictor-config", args->predictor_config, "YAML options of the predictor");
  cmd->add_option("--gamma", args->gamma, "occupancy weight gamma");
  cmd->add_option("--tau", args->taus, "slices to draw")->delimiter(',');
  cmd->callback([args] { RunRenderCostVolume(*args); });
}

}  // namespace g2dp
