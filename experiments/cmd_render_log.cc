// `g2dp render log --log FILE --scenario FILE --out PNG [--steps 0,50,100] [--width 80]`: draws
// a SimulationLog as a strip of bird's-eye panels centred on the ego, one per chosen step: map,
// objects, the ego's trail and box, and the trajectory the planner returned at that step.
#include <iomanip>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "evaluation/simulation_log.h"
#include "experiments/bev_canvas.h"
#include "experiments/commands.h"
#include "scenarios/scenario_io.h"

namespace g2dp {
namespace {

struct RenderLogArgs {
  std::string log;
  std::string scenario;
  std::string out;
  std::string steps;  // empty: 4 evenly spaced
  double width_m = 80.0;
  double height_m = 60.0;
  double meters_per_pixel = 0.1;
};

Color ColorOf(AgentType type) {
  switch (type) {
    case AgentType::kVehicle:
      return {60, 110, 200};
    case AgentType::kPedestrian:
      return {240, 150, 30};
    case AgentType::kBicycle:
      return {150, 60, 190};
    default:
      return {120, 120, 120};
  }
}

std::vector<int> ParseSteps(const std::string& text, int count) {
  std::vector<int> steps;
  if (text.empty()) {
    for (int k = 0; k < 4; ++k) steps.push_back(std::max(0, (count - 1) * k / 3));
    return steps;
  }
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const int step = std::stoi(item);
    if (step < 0 || step >= count) {
      throw std::invalid_argument("--steps: step " + item + " outside the log's 0.." +
                                  std::to_string(count - 1));
    }
    steps.push_back(step);
  }
  return steps;
}

cv::Mat Panel(const Scenario& scenario, const SimulationLog& log, int step,
              const RenderLogArgs& args) {
  const SimulationStep& s = log.steps[step];
  BevCanvas::Options options;
  options.center = scenario.ego_vehicle.BoxAt(s.ego.pose).center;
  options.width_m = args.width_m;
  options.height_m = args.height_m;
  options.meters_per_pixel = args.meters_per_pixel;
  BevCanvas canvas(options);
  for (const Polygon& p : scenario.map.drivable_area) canvas.FillPolygon(p, {225, 225, 225});
  for (const Lane& lane : scenario.map.lanes) {
    canvas.FillPolygon(lane.AsPolygon(), {205, 205, 210}, 0.6);
    canvas.DrawPolyline(lane.centerline.points(), {255, 255, 255}, 1, 1.0);
  }
  for (const TrackedObject& o : s.objects) {
    canvas.DrawBox(o.box, ColorOf(o.type), {20, 20, 20}, 0.9);
  }
  std::vector<Vec2> trail;
  for (int k = 0; k <= step; ++k) trail.push_back(log.steps[k].ego.pose.position());
  canvas.DrawPolyline(trail, {200, 60, 60}, 2);
  std::vector<Vec2> plan;
  for (const Pose2& p : s.plan.poses) plan.push_back(p.position());
  canvas.DrawPolyline(plan, {30, 160, 60}, 2);
  canvas.DrawBox(scenario.ego_vehicle.BoxAt(s.ego.pose), {220, 50, 50}, {0, 0, 0}, 1.0, 2);
  std::ostringstream label;
  label << log.planner << " " << SimulationModeToString(log.mode) << "  step " << step
        << "  t=" << std::fixed << std::setprecision(1) << s.ego.time << " s  v=" << s.ego.vx
        << " m/s";
  canvas.DrawTextAtPixel({8, 20}, label.str(), {20, 20, 20}, 0.5, true);
  canvas.DrawScaleBar();
  return canvas.image().clone();
}

void RunRenderLog(const RenderLogArgs& args) {
  const SimulationLog log = ReadSimulationLog(args.log);
  const Scenario scenario = ReadScenario(args.scenario);
  if (log.steps.empty()) throw std::runtime_error(args.log + ": the log has no steps");
  if (log.scenario_id != scenario.id) {
    throw std::invalid_argument(args.log + " is of scenario '" + log.scenario_id + "', not '" +
                                scenario.id + "'");
  }
  std::vector<cv::Mat> panels;
  for (int step : ParseSteps(args.steps, static_cast<int>(log.steps.size()))) {
    panels.push_back(Panel(scenario, log, step, args));
  }
  cv::Mat strip;
  cv::hconcat(panels, strip);
  if (!cv::imwrite(args.out, strip)) throw std::runtime_error("cannot write " + args.out);
  std::cout << "wrote " << args.out << " (" << panels.size() << " panels)\n";
}

}  // namespace

void AddRenderLogCommand(CLI::App& app) {
  auto args = std::make_shared<RenderLogArgs>();
  CLI::App* group = GroupCommand(app, "render", "Draw simulation logs and other results");
  CLI::App* cmd = group->add_subcommand("log", "A SimulationLog as a PNG strip of BEV panels");
  cmd->add_option("--log", args->log, "simulation log (.json or .json.gz)")->required();
  cmd->add_option("--scenario", args->scenario, "the scenario file it was run on")->required();
  cmd->add_option("--out", args->out, "output PNG")->required();
  cmd->add_option("--steps", args->steps, "comma-separated steps (default: 4 evenly spaced)");
  cmd->add_option("--width", args->width_m, "panel width (m)")->capture_default_str();
  cmd->add_option("--height", args->height_m, "panel height (m)")->capture_default_str();
  cmd->add_option("--resolution", args->meters_per_pixel, "m per pixel")->capture_default_str();
  cmd->callback([args] { RunRenderLog(*args); });
}

}  // namespace g2dp
