// Scenario -> JSON (format version 1, docs/scenario_format.md).
#include <cmath>
#include <string>

#include "scenarios/scenario_io.h"
#include "scenarios/scenario_io_layout.h"

namespace g2dp {
namespace {

using nlohmann::json;

json PointJson(const Vec2& p) { return json::array({p.x(), p.y()}); }

json PointsJson(const std::vector<Vec2>& points) {
  json out = json::array();
  for (const Vec2& p : points) out.push_back(PointJson(p));
  return out;
}

json PoseJson(const Pose2& pose) {
  return json{{"x", pose.x}, {"y", pose.y}, {"heading", pose.heading}};
}

json LaneJson(const Lane& lane) {
  return json{{"id", lane.id},
              {"centerline", PointsJson(lane.centerline.points())},
              {"left_boundary", PointsJson(lane.left_boundary)},
              {"right_boundary", PointsJson(lane.right_boundary)},
              {"width", lane.width},
              {"speed_limit", lane.speed_limit},
              {"predecessors", lane.predecessors},
              {"successors", lane.successors},
              {"left_neighbor", lane.left_neighbor},
              {"right_neighbor", lane.right_neighbor},
              {"is_connector", lane.is_connector},
              {"roadblock_id", lane.roadblock_id},
              {"intersection_id", lane.intersection_id}};
}

template <typename Area>
json AreasJson(const std::vector<Area>& areas) {
  json out = json::array();
  for (const Area& area : areas)
    out.push_back({{"id", area.id}, {"polygon", PointsJson(area.polygon)}});
  return out;
}

json TrafficLightJson(const TrafficLight& light) {
  std::string states;
  states.reserve(light.states.size());
  for (TrafficLightState s : light.states) states.push_back(scenario_io_internal::LightLetter(s));
  return json{{"id", light.id},
              {"lane_ids", light.lane_ids},
              {"stop_line", PoseJson({light.stop_line_center.x(), light.stop_line_center.y(),
                                      light.stop_line_heading})},
              {"states", states}};
}

json MapJson(const Map& map) {
  json lanes = json::array();
  for (const Lane& lane : map.lanes) lanes.push_back(LaneJson(lane));
  json drivable = json::array();
  for (const Polygon& polygon : map.drivable_area) drivable.push_back(PointsJson(polygon));
  json lights = json::array();
  for (const TrafficLight& light : map.traffic_lights) lights.push_back(TrafficLightJson(light));
  json out{{"lanes", lanes},
           {"crosswalks", AreasJson(map.crosswalks)},
           {"intersections", AreasJson(map.intersections)},
           {"walkways", AreasJson(map.walkways)},
           {"drivable_area", drivable},
           {"traffic_lights", lights}};
  // Written only when present, so maps without a zone keep their version-1 bytes.
  if (!map.pickup_zones.empty()) out["pickup_zones"] = AreasJson(map.pickup_zones);
  return out;
}

json AgentJson(const Agent& agent) {
  json states = json::array();
  std::string valid;
  valid.reserve(agent.states.size());
  for (const AgentState& s : agent.states) {
    states.push_back(json::array({s.x, s.y, s.heading, s.vx, s.vy}));
    valid.push_back(s.valid ? '1' : '0');
  }
  return json{{"id", agent.id},         {"type", AgentTypeToString(agent.type)},
              {"length", agent.length}, {"width", agent.width},
              {"states", states},       {"valid", valid}};
}

json VehicleJson(const VehicleParameters& v) {
  return json{{"width", v.width},
              {"front_length", v.front_length},
              {"rear_length", v.rear_length},
              {"wheel_base", v.wheel_base},
              {"cog_position_from_rear_axle", v.cog_position_from_rear_axle},
              {"height", v.height},
              {"max_steering_angle", v.max_steering_angle}};
}

json EgoStateJson(const EgoState& s) {
  json out = json::object();
  const std::array<double, 12> row = scenario_io_internal::EgoStateRow(s);
  for (size_t i = 0; i < row.size(); ++i) out[scenario_io_internal::kEgoColumns[i]] = row[i];
  return out;
}

json ExpertLogJson(const std::vector<EgoState>& log) {
  json states = json::array();
  for (const EgoState& s : log) states.push_back(scenario_io_internal::EgoStateRow(s));
  json columns = json::array();
  for (const char* name : scenario_io_internal::kEgoColumns) columns.push_back(name);
  return json{{"columns", columns}, {"states", states}};
}

json RouteJson(const Route& route) {
  json out{{"lane_ids", route.lane_ids}, {"goal", PoseJson(route.goal)}};
  out["goal_region"] = route.goal_region ? PointsJson(*route.goal_region) : json(nullptr);
  return out;
}

// The JSON pointer of the first non-finite number in `value` is prepended to `path` (built only
// on the way back from a hit); returns false when every number is finite.
bool FindNonFinite(const json& value, std::string* path) {
  if (value.is_number_float()) return !std::isfinite(value.get<double>());
  if (value.is_array()) {
    for (size_t i = 0; i < value.size(); ++i) {
      if (FindNonFinite(value[i], path)) {
        *path = "/" + std::to_string(i) + *path;
        return true;
      }
    }
  } else if (value.is_object()) {
    for (const auto& item : value.items()) {
      if (FindNonFinite(item.value(), path)) {
        *path = "/" + item.key() + *path;
        return true;
      }
    }
  }
  return false;
}

}  // namespace

json ScenarioToJson(const Scenario& scenario) {
  json agents = json::array();
  for (const Agent& agent : scenario.agents) agents.push_back(AgentJson(agent));
  json out{{"format_version", Scenario::kFormatVersion},
           {"id", scenario.id},
           {"type", scenario.type},
           {"tags", scenario.tags},
           {"seed", scenario.seed},
           {"dt", scenario.dt},
           {"history_frames", scenario.history_frames},
           {"num_frames", scenario.num_frames},
           {"map", MapJson(scenario.map)},
           {"agents", agents},
           {"ego_vehicle", VehicleJson(scenario.ego_vehicle)},
           {"ego_initial", EgoStateJson(scenario.ego_initial)},
           {"expert_log", ExpertLogJson(scenario.expert_log)},
           {"route", RouteJson(scenario.route)}};
  std::string bad;
  if (FindNonFinite(out, &bad)) {
    throw ScenarioFormatError("scenario '" + scenario.id + "' cannot be written: field '" + bad +
                              "' is not finite");
  }
  return out;
}

}  // namespace g2dp
