// `render cost-volume` and `render guidance`: the CLI of the viz/ renders of a cost volume and of
// one guided planning call.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/config.h"
#include "experiments/assembly/guided_planner_factory.h"
#include "experiments/cli/commands.h"
#include "experiments/viz/render_cost_volume.h"
#include "experiments/viz/render_guidance.h"
#include "occupancy/cost_volume_builder.h"
#include "occupancy/log_input.h"
#include "occupancy/occupancy_predictor.h"
#include "scenarios/scenario_io.h"

namespace g2dp {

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

namespace {

struct RenderGuidanceArgs {
  std::string scenario;
  std::string out;
  int step = 0;
  std::string planner = "grid";
  RenderGuidanceOptions options;
  std::vector<std::string> overrides;
};

void RunRenderGuidance(const RenderGuidanceArgs& args) {
  const Scenario scenario = ReadScenario(args.scenario);
  const int frame = scenario.start_frame() + args.step;
  ConfigNode overrides;
  overrides.ApplyOverrides(args.overrides);
  auto planner = MakeGuidedPlanner(args.planner, GuidedPlannerConfig(args.planner, overrides));
  planner->Reset(scenario);
  const PlannerInput input = LogPlannerInput(scenario, frame);
  const GuidanceSnapshot snapshot = planner->Snapshot(input);
  const cv::Mat image = RenderGuidance(scenario, frame, snapshot, args.planner, args.options);
  const std::filesystem::path out(args.out);
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  if (!cv::imwrite(args.out, image)) throw std::runtime_error("cannot write '" + args.out + "'");
  std::cout << "wrote " << args.out << " (" << args.planner << ", frame " << frame
            << ", E unguided " << snapshot.unguided_energy << ", guided " << snapshot.guided_energy
            << ")\n";
}

}  // namespace

void AddRenderGuidanceCommand(CLI::App& app) {
  CLI::App* group = GroupCommand(app, "render", "Draw simulation logs and other results");
  CLI::App* cmd = group->add_subcommand(
      "guidance", "One planning call with and without guidance over the cost volume");
  auto args = std::make_shared<RenderGuidanceArgs>();
  cmd->add_option("--scenario", args->scenario, "scenario file")->required();
  cmd->add_option("--out", args->out, "PNG to write")->required();
  cmd->add_option("--step", args->step, "planning step K: frame = start frame + K");
  cmd->add_option("--planner", args->planner,
                  "guided planner (experiments/configs/guidance/<name>.yaml)");
  cmd->add_option("--tau", args->options.tau, "cost slice drawn; 0 = max over tau");
  cmd->add_option("--view", args->options.view_m, "side of the square view (m)");
  cmd->add_option("--arrow-scale", args->options.arrow_scale, "arrow m per unit gradient");
  cmd->add_option("overrides", args->overrides,
                  "dotted planner overrides, e.g. diffusion.checkpoint=DIR guidance.scale=1.0");
  cmd->callback([args] { RunRenderGuidance(*args); });
}

}  // namespace g2dp
