// Scenario renders (see render_scenario.h).
#include "experiments/viz/render_scenario.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

namespace g2dp {
namespace {

// Palette (RGB).
constexpr Color kBackground{233, 236, 230};
constexpr Color kWalkway{216, 208, 192};
constexpr Color kDrivable{204, 204, 204};
constexpr Color kLaneFill{214, 214, 214};
constexpr Color kBoundary{120, 120, 120};
constexpr Color kCenterline{250, 250, 250};
constexpr Color kConnectorLine{236, 236, 236};
constexpr Color kCrosswalk{250, 250, 250};
constexpr Color kIntersection{150, 150, 150};
constexpr Color kRoute{120, 170, 230};
constexpr Color kExpert{200, 60, 200};
constexpr Color kGoal{30, 150, 60};
constexpr Color kEgo{40, 90, 220};
constexpr Color kInk{25, 25, 25};
constexpr Color kVehicle{235, 140, 40};
constexpr Color kPedestrian{210, 40, 40};
constexpr Color kBicycle{40, 160, 160};
constexpr Color kStatic{110, 110, 110};

Color TypeColor(AgentType type) {
  switch (type) {
    case AgentType::kVehicle:
      return kVehicle;
    case AgentType::kPedestrian:
      return kPedestrian;
    case AgentType::kBicycle:
      return kBicycle;
    case AgentType::kStaticObject:
      return kStatic;
  }
  return kStatic;
}

Color LightColor(TrafficLightState state) {
  switch (state) {
    case TrafficLightState::kGreen:
      return Color{20, 180, 40};
    case TrafficLightState::kYellow:
      return Color{240, 200, 0};
    case TrafficLightState::kRed:
      return Color{220, 20, 20};
    case TrafficLightState::kUnknown:
      break;
  }
  return Color{90, 90, 90};
}

EgoState EgoAt(const Scenario& s, int frame) {
  if (s.has_expert_log() && frame < static_cast<int>(s.expert_log.size())) {
    return s.expert_log[frame];
  }
  return s.ego_initial;
}

struct Bounds {
  Vec2 lo = Vec2::Constant(1e300);
  Vec2 hi = Vec2::Constant(-1e300);
  void Add(const Vec2& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
};

void DrawLanes(BevCanvas& canvas, const Map& map) {
  for (const Lane& lane : map.lanes) canvas.FillPolygon(lane.AsPolygon(), kLaneFill);
  for (const Lane& lane : map.lanes) {
    if (lane.is_connector) {
      canvas.DrawPolyline(lane.centerline.points(), kConnectorLine, 1, 1.0);
      continue;
    }
    const Polygon area = lane.AsPolygon();
    const size_t n_left =
        lane.left_boundary.empty() ? lane.centerline.points().size() : lane.left_boundary.size();
    canvas.DrawPolyline(std::vector<Vec2>(area.begin(), area.begin() + n_left), kBoundary);
    canvas.DrawPolyline(std::vector<Vec2>(area.begin() + n_left, area.end()), kBoundary);
    canvas.DrawPolyline(lane.centerline.points(), kCenterline, 1, 2.0);
  }
}

void DrawTrafficLights(BevCanvas& canvas, const Map& map, int frame) {
  for (const TrafficLight& light : map.traffic_lights) {
    TrafficLightState state = TrafficLightState::kUnknown;
    if (!light.states.empty()) {
      state = light.states[std::clamp<int>(frame, 0, static_cast<int>(light.states.size()) - 1)];
    }
    double half_width = 1.75;
    if (!light.lane_ids.empty() && map.FindLane(light.lane_ids[0]) != nullptr) {
      half_width = 0.5 * map.FindLane(light.lane_ids[0])->width;
    }
    const Vec2 left(-std::sin(light.stop_line_heading), std::cos(light.stop_line_heading));
    canvas.DrawPolyline(
        {light.stop_line_center - half_width * left, light.stop_line_center + half_width * left},
        LightColor(state), 4);
  }
}

void DrawRoute(BevCanvas& canvas, const Scenario& s) {
  for (int id : s.route.lane_ids) {
    const Lane* lane = s.map.FindLane(id);
    if (lane != nullptr) canvas.FillPolygon(lane->AsPolygon(), kRoute, 0.35);
  }
}

void DrawGoal(BevCanvas& canvas, const Route& route) {
  if (route.goal_region) {
    canvas.FillPolygon(*route.goal_region, kGoal, 0.2);
    canvas.DrawPolygon(*route.goal_region, kGoal, 2);
  }
  const Vec2 p = route.goal.position();
  const Vec2 d(std::cos(route.goal.heading), std::sin(route.goal.heading));
  canvas.DrawCircle(p, 6, kGoal);
  canvas.DrawArrow(p, p + 4.0 * d, kGoal, 2);
}

void DrawExpertLog(BevCanvas& canvas, const Scenario& s, int frame) {
  if (!s.has_expert_log()) return;
  std::vector<Vec2> past, future;
  for (int k = 0; k < static_cast<int>(s.expert_log.size()); ++k) {
    (k <= frame ? past : future).push_back(s.expert_log[k].pose.position());
  }
  if (!past.empty()) future.insert(future.begin(), past.back());
  canvas.DrawPolyline(past, Color{225, 170, 225}, 2);
  canvas.DrawPolyline(future, kExpert, 2);
}

void DrawAgents(BevCanvas& canvas, const Scenario& s, int frame,
                const RenderScenarioOptions& options) {
  const int horizon = static_cast<int>(std::lround(options.future_s / s.dt));
  for (const Agent& agent : s.agents) {
    if (!agent.ValidAt(frame)) continue;
    std::vector<Vec2> path;
    const int last = std::min<int>(frame + horizon, static_cast<int>(agent.states.size()) - 1);
    for (int k = frame; k <= last && agent.ValidAt(k); ++k) {
      path.push_back(agent.states[k].position());
    }
    canvas.DrawPolyline(path, TypeColor(agent.type), 1);
  }
  for (const Agent& agent : s.agents) {
    if (!agent.ValidAt(frame)) continue;
    const OrientedBox box = agent.BoxAt(frame);
    canvas.DrawBox(box, TypeColor(agent.type), kInk, 0.85);
    if (options.show_agent_ids) {
      canvas.DrawText(box.center + Vec2(0.5 * box.length, 0.5 * box.length),
                      std::to_string(agent.id), kInk, 0.35);
    }
  }
}

void DrawTitle(BevCanvas& canvas, const Scenario& s, int frame) {
  std::ostringstream line;
  line.precision(1);
  line << std::fixed << s.id << "  [" << (s.type.empty() ? "untyped" : s.type) << "]  frame "
       << frame << "  t = " << s.TimeOf(frame) << " s";
  int baseline = 0;
  const double width =
      cv::getTextSize(line.str(), cv::FONT_HERSHEY_SIMPLEX, 0.55, 1, &baseline).width;
  const double scale = 0.55 * std::min(1.0, (canvas.width_px() - 20) / width);
  canvas.DrawTextAtPixel({10, 22}, line.str(), kInk, scale, true);
  if (!s.has_expert_log() && frame != s.start_frame()) {
    canvas.DrawTextAtPixel({10, 44}, "no expert log: ego shown at its start", kInk, 0.45, true);
  }
}

}  // namespace

bool RenderScenarioOptions::IsValid(std::string* error) const {
  if (!(meters_per_pixel > 0) || view_size_m < 0 || !(min_view_m > 0) || max_view_m < min_view_m ||
      max_image_px < 64 || future_s < 0) {
    *error =
        "resolution and view sizes must be positive, max_view_m >= min_view_m, "
        "max_image_px >= 64, future_s >= 0";
    return false;
  }
  return true;
}

int RenderFrame(const Scenario& scenario, const RenderScenarioOptions& options) {
  if (options.frame < 0) return scenario.start_frame();
  return std::min(options.frame, std::max(0, scenario.num_frames - 1));
}

BevCanvas::Options FitScenarioView(const Scenario& s, const RenderScenarioOptions& options) {
  const int frame = RenderFrame(s, options);
  const Vec2 ego = EgoAt(s, frame).pose.position();
  Bounds bounds;
  bounds.Add(ego);
  bounds.Add(s.route.goal.position());
  for (const EgoState& e : s.expert_log) bounds.Add(e.pose.position());
  for (const Agent& agent : s.agents) {
    if (agent.ValidAt(frame) && (agent.states[frame].position() - ego).norm() < 50.0) {
      bounds.Add(agent.states[frame].position());
    }
  }
  const Vec2 extent = (bounds.hi - bounds.lo).array() + 30.0;
  double side = options.view_size_m > 0
                    ? options.view_size_m
                    : std::clamp(extent.maxCoeff(), options.min_view_m, options.max_view_m);
  BevCanvas::Options view;
  // A clamped view stays centred on the ego so that it is always in the picture.
  view.center = side < extent.maxCoeff() ? ego : Vec2(0.5 * (bounds.lo + bounds.hi));
  view.width_m = side;
  view.height_m = side;
  view.meters_per_pixel = std::max(options.meters_per_pixel, side / options.max_image_px);
  view.background = kBackground;
  return view;
}

void DrawScenarioMap(BevCanvas& canvas, const Scenario& s, int frame) {
  const Map& map = s.map;
  for (const Walkway& w : map.walkways) canvas.FillPolygon(w.polygon, kWalkway);
  for (const Polygon& p : map.drivable_area) canvas.FillPolygon(p, kDrivable);
  for (const Intersection& i : map.intersections) canvas.FillPolygon(i.polygon, kLaneFill);
  DrawLanes(canvas, map);
  for (const Intersection& i : map.intersections) canvas.DrawPolygon(i.polygon, kIntersection);
  for (const Crosswalk& c : map.crosswalks) {
    canvas.FillPolygon(c.polygon, kCrosswalk, 0.8);
    canvas.DrawPolygon(c.polygon, kBoundary);
  }
  DrawRoute(canvas, s);
  DrawTrafficLights(canvas, map, frame);
}

void DrawScenario(BevCanvas& canvas, const Scenario& s, const RenderScenarioOptions& options) {
  const int frame = RenderFrame(s, options);
  DrawScenarioMap(canvas, s, frame);
  DrawGoal(canvas, s.route);
  if (options.show_expert_log) DrawExpertLog(canvas, s, frame);
  DrawAgents(canvas, s, frame, options);
  const Pose2 ego = EgoAt(s, frame).pose;
  const OrientedBox box = s.ego_vehicle.BoxAt(ego);
  canvas.DrawBox(box, kEgo, kInk, 0.9, 2);
  canvas.DrawArrow(
      ego.position(),
      ego.position() + (box.length + 2.0) * Vec2(std::cos(ego.heading), std::sin(ego.heading)),
      kEgo, 2);
  canvas.DrawScaleBar();
  DrawTitle(canvas, s, frame);
}

cv::Mat RenderScenario(const Scenario& scenario, const RenderScenarioOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("render options: " + error);
  BevCanvas canvas(FitScenarioView(scenario, options));
  DrawScenario(canvas, scenario, options);
  return canvas.image();
}

void WriteScenarioPng(const Scenario& scenario, const std::string& path,
                      const RenderScenarioOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("render options: " + error);
  BevCanvas canvas(FitScenarioView(scenario, options));
  DrawScenario(canvas, scenario, options);
  canvas.WritePng(path);
}

}  // namespace g2dp
