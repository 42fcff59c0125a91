// The scenario type registry and the helpers shared by the builders (see scenario_types.h).
#include "scenarios/scenario_types.h"

#include <algorithm>
#include <cmath>

#include "scenarios/scenario_types_common.h"

namespace g2dp {

const std::vector<std::string>& NuplanScenarioTypes() {
  static const std::vector<std::string> types = {
      "starting_left_turn",
      "starting_right_turn",
      "starting_straight_traffic_light_intersection_traversal",
      "stopping_with_lead",
      "high_lateral_acceleration",
      "high_magnitude_speed",
      "low_magnitude_speed",
      "traversing_pickup_dropoff",
      "waiting_for_pedestrian_to_cross",
      "behind_long_vehicle",
      "stationary_in_traffic",
      "near_multiple_vehicles",
      "changing_lane",
      "following_lane_with_lead"};
  return types;
}

const std::vector<std::string>& InterplanScenarioTypes() {
  static const std::vector<std::string> types = {"nudge_around_parked_vehicle", "high_traffic",
                                                 "jaywalking_pedestrian"};
  return types;
}

void RegisterBuiltinScenarioTypes(ScenarioTypeRegistry& registry) {
  RegisterRoadScenarioTypes(registry);
  RegisterIntersectionScenarioTypes(registry);
  RegisterInterplanScenarioTypes(registry);
}

const ScenarioTypeRegistry& BuiltinScenarioTypes() {
  static const ScenarioTypeRegistry registry = [] {
    ScenarioTypeRegistry r("scenario type");
    RegisterBuiltinScenarioTypes(r);
    return r;
  }();
  return registry;
}

double RoadLengthFor(double speed_limit, double ego_s) {
  return std::max(320.0, 1.15 * speed_limit * 17.5 + ego_s + 160.0);
}

std::vector<RoadCurve> GentleCurves(Sampler& rng, double length, double p, double min_radius) {
  std::vector<RoadCurve> curves;
  if (!rng.Bernoulli(p)) return curves;
  const int n = rng.Int(1, 2);
  for (int i = 0; i < n; ++i) {
    RoadCurve c;
    c.s_begin = rng.Uniform(0.1, 0.7) * length;
    c.length = rng.Uniform(40.0, 150.0);
    c.transition = rng.Uniform(30.0, 60.0);
    c.curvature = (rng.Bernoulli(0.5) ? 1.0 : -1.0) / rng.Uniform(min_radius, 4.0 * min_radius);
    curves.push_back(c);
  }
  return curves;
}

std::shared_ptr<const LanePath> BuildRoadScene(SceneBuilder& b, RoadScene& scene) {
  std::string error;
  if (b.lane_width() > 0.0) scene.road.lane_width = b.lane_width();
  if (!scene.road.IsValid(&error)) throw std::logic_error("road scene: " + error);
  b.SetLayout(BuildRoad(scene.road));
  RoadLayout& layout = b.layout();
  const int lanes_f = static_cast<int>(layout.forward[0].size());
  scene.ego_lane = std::clamp(scene.ego_lane, 0, lanes_f - 1);
  auto ego_path = b.Path(layout.ForwardChain(0, scene.ego_lane));
  b.SetEgo(ego_path, scene.ego_s, scene.ego_speed);
  const double density = scene.density * (1.0 + 0.5 * b.difficulty());
  const double flow = 0.85 * layout.speed_limit;
  const double ego_c = scene.ego_s + 1.46;
  for (int j = 0; j < lanes_f; ++j) {
    auto path = j == scene.ego_lane ? ego_path : b.Path(layout.ForwardChain(0, j));
    if (j == scene.ego_lane) {
      b.FillLane(path, 0.0, ego_c - scene.reserve_behind, scene.ego_speed, density);
      b.FillLane(path, ego_c + scene.reserve_ahead, path->length(), flow, density * 0.7);
    } else {
      b.FillLane(path, 0.0, path->length(), flow, density);
    }
  }
  const int last = static_cast<int>(layout.backward.size()) - 1;
  for (size_t j = 0; j < layout.backward[last].size(); ++j) {
    auto path = b.Path(layout.BackwardChain(last, static_cast<int>(j)));
    b.FillLane(path, 0.0, path->length(), flow, density);
  }
  if (scene.cyclists && layout.speed_limit <= 14.0 && b.rng().Bernoulli(0.35)) {
    auto path = b.Path(layout.ForwardChain(0, lanes_f - 1));
    const double s = scene.ego_lane == lanes_f - 1
                         ? b.rng().Uniform(0.0, std::max(1.0, ego_c - 30.0))
                         : b.rng().Uniform(0.0, 200.0);
    b.Place(b.Cyclist(path, s, b.rng().Uniform(3.0, 5.0)), 1.0);
  }
  b.AddWalkers(scene.walkers);
  return ego_path;
}

int AddLead(SceneBuilder& b, const std::shared_ptr<const LanePath>& path, double gap, double v,
            bool long_vehicle) {
  Actor lead = b.Vehicle(path, 0.0, v, long_vehicle);
  lead.s = b.ego().s + b.ego().front + gap + 0.5 * lead.length;
  lead.idm.lane_changes = false;
  lead.lateral.Reset(0.0);
  const int id = lead.id;
  return b.Place(lead, 0.3) ? id : -1;
}

int AddCutIn(SceneBuilder& b, int side, double t) {
  RoadLayout& layout = b.layout();
  // The ego's lane index in section 0.
  int j_ego = -1;
  for (size_t j = 0; j < layout.forward[0].size(); ++j) {
    if (b.ego().path->lane_ids().front() == layout.forward[0][j]) j_ego = static_cast<int>(j);
  }
  const int j = j_ego + side;  // lane index grows to the right
  if (j_ego < 0 || j < 0 || j >= static_cast<int>(layout.forward[0].size())) return -1;
  auto path = b.Path(layout.ForwardChain(0, j));
  Actor a = b.Vehicle(path, 0.0, b.ego().v * b.rng().Uniform(0.95, 1.1));
  a.s = b.ego().s + b.rng().Uniform(4.0, 14.0) + a.length;
  a.cut_in_time = t;
  a.cut_in_direction = side > 0 ? 1 : -1;  // towards the ego: left when it starts on its right
  a.idm.lane_change_time = b.rng().Uniform(2.5, 4.0);
  a.idm.desired_speed = b.ego().idm.desired_speed * b.rng().Uniform(0.8, 0.95);
  const int id = a.id;
  return b.Place(a, 0.8) ? id : -1;
}

const Agent* AgentById(const Scenario& sc, int id) { return sc.FindAgent(id); }

double EgoSpeed(const Scenario& sc, int frame) { return sc.expert_log[frame].vx; }

int FramesAhead(const Scenario& sc, const EgoPathFrame& path, const Agent& agent, double max_gap,
                double lateral, double min_ego_speed) {
  int count = 0;
  for (int k = sc.start_frame(); k < sc.num_frames; ++k) {
    const double gap = path.GapAhead(agent, k, lateral);
    if (gap > -2.0 && gap < max_gap && EgoSpeed(sc, k) >= min_ego_speed) ++count;
  }
  return count;
}

bool Fail(std::string* why, const std::string& message) {
  if (why) *why = message;
  return false;
}

}  // namespace g2dp
