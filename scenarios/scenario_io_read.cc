// JSON -> Scenario with validation of every field (format version 1, docs/scenario_format.md).
#include <set>
#include <string>

#include "scenarios/scenario_io.h"
#include "scenarios/scenario_io_field.h"
#include "scenarios/scenario_io_layout.h"

namespace g2dp {
namespace {

using nlohmann::json;
using scenario_io_internal::Field;
using scenario_io_internal::NumberAt;

// Frame counts a reader needs while checking per-frame arrays.
struct Frames {
  int num_frames = 0;
};

Polygon ReadPolygon(const Field& field) {
  Polygon polygon = field.Points();
  if (polygon.size() < 3) field.Fail("must have at least 3 points");
  return polygon;
}

Lane ReadLane(const Field& f) {
  f.CheckKeys({"id", "centerline", "left_boundary", "right_boundary", "width", "speed_limit",
               "predecessors", "successors", "left_neighbor", "right_neighbor", "is_connector",
               "roadblock_id", "intersection_id"});
  Lane lane;
  lane.id = f["id"].Int();
  const std::vector<Vec2> centerline = f["centerline"].Points();
  if (centerline.size() < 2) f["centerline"].Fail("must have at least 2 points");
  lane.centerline = Polyline(centerline);
  if (lane.centerline.points().size() != centerline.size()) {
    f["centerline"].Fail("must not repeat a point");
  }
  lane.left_boundary = f["left_boundary"].Points();
  lane.right_boundary = f["right_boundary"].Points();
  lane.width = f["width"].Positive();
  lane.speed_limit = f["speed_limit"].NonNegative();
  lane.predecessors = f["predecessors"].Ints();
  lane.successors = f["successors"].Ints();
  lane.left_neighbor = f["left_neighbor"].Int();
  lane.right_neighbor = f["right_neighbor"].Int();
  lane.is_connector = f["is_connector"].Bool();
  lane.roadblock_id = f["roadblock_id"].Int();
  lane.intersection_id = f["intersection_id"].Int();
  return lane;
}

template <typename Area>
std::vector<Area> ReadAreas(const Field& f) {
  std::vector<Area> areas(f.ArraySize());
  std::set<int> ids;
  for (size_t i = 0; i < areas.size(); ++i) {
    const Field item = f.At(i);
    item.CheckKeys({"id", "polygon"});
    areas[i].id = item["id"].Int();
    if (!ids.insert(areas[i].id).second) item["id"].Fail("repeats an id");
    areas[i].polygon = ReadPolygon(item["polygon"]);
  }
  return areas;
}

TrafficLight ReadTrafficLight(const Field& f, const Frames& frames) {
  f.CheckKeys({"id", "lane_ids", "stop_line", "states"});
  TrafficLight light;
  light.id = f["id"].Int();
  light.lane_ids = f["lane_ids"].Ints();
  const Pose2 stop = f["stop_line"].Pose();
  light.stop_line_center = stop.position();
  light.stop_line_heading = stop.heading;
  const Field states = f["states"];
  const std::string letters = states.String();
  if (!letters.empty() && static_cast<int>(letters.size()) != frames.num_frames) {
    states.Fail("has " + std::to_string(letters.size()) + " states, expected num_frames = " +
                std::to_string(frames.num_frames) + " (or none)");
  }
  for (char c : letters) {
    const int state = scenario_io_internal::LightFromLetter(c);
    if (state < 0) states.Fail(std::string("has unknown state letter '") + c + "' (use U G Y R)");
    light.states.push_back(static_cast<TrafficLightState>(state));
  }
  return light;
}

// Throws when an id in `field` (an int array) names no lane.
void CheckLaneRefs(const Field& field, const std::set<int>& lane_ids, bool allow_none) {
  auto check = [&](const Field& item) {
    const int id = item.Int();
    if (allow_none && id == -1) return;
    if (!lane_ids.count(id)) item.Fail("refers to unknown lane " + std::to_string(id));
  };
  if (field.value().is_array()) {
    for (size_t i = 0; i < field.ArraySize(); ++i) check(field.At(i));
  } else {
    check(field);
  }
}

Map ReadMap(const Field& f, const Frames& frames, std::set<int>* lane_ids) {
  f.CheckKeys({"lanes", "crosswalks", "intersections", "walkways", "pickup_zones", "drivable_area",
               "traffic_lights"});
  Map map;
  const Field lanes = f["lanes"];
  for (size_t i = 0; i < lanes.ArraySize(); ++i) {
    map.lanes.push_back(ReadLane(lanes.At(i)));
    if (!lane_ids->insert(map.lanes.back().id).second) lanes.At(i)["id"].Fail("repeats a lane id");
  }
  for (size_t i = 0; i < map.lanes.size(); ++i) {
    const Field lane = lanes.At(i);
    CheckLaneRefs(lane["predecessors"], *lane_ids, false);
    CheckLaneRefs(lane["successors"], *lane_ids, false);
    CheckLaneRefs(lane["left_neighbor"], *lane_ids, true);
    CheckLaneRefs(lane["right_neighbor"], *lane_ids, true);
  }
  map.crosswalks = ReadAreas<Crosswalk>(f["crosswalks"]);
  map.intersections = ReadAreas<Intersection>(f["intersections"]);
  map.walkways = ReadAreas<Walkway>(f["walkways"]);
  // Optional (files written before the layer existed, and maps without a zone, omit it).
  if (f.Has("pickup_zones")) map.pickup_zones = ReadAreas<PickupZone>(f["pickup_zones"]);
  const Field drivable = f["drivable_area"];
  for (size_t i = 0; i < drivable.ArraySize(); ++i) {
    map.drivable_area.push_back(ReadPolygon(drivable.At(i)));
  }
  const Field lights = f["traffic_lights"];
  for (size_t i = 0; i < lights.ArraySize(); ++i) {
    map.traffic_lights.push_back(ReadTrafficLight(lights.At(i), frames));
    CheckLaneRefs(lights.At(i)["lane_ids"], *lane_ids, false);
  }
  map.BuildIndex();
  return map;
}

Agent ReadAgent(const Field& f, const Frames& frames) {
  f.CheckKeys({"id", "type", "length", "width", "states", "valid"});
  Agent agent;
  agent.id = f["id"].Int();
  const Field type = f["type"];
  try {
    agent.type = StringToAgentType(type.String());
  } catch (const std::invalid_argument& e) {
    type.Fail(std::string("is invalid: ") + e.what());
  }
  agent.length = f["length"].Positive();
  agent.width = f["width"].Positive();
  const Field states = f["states"];
  const size_t n = states.ArraySize(frames.num_frames);
  const Field valid = f["valid"];
  const std::string flags = valid.String();
  if (flags.size() != n) {
    valid.Fail("has " + std::to_string(flags.size()) +
               " flags, expected num_frames = " + std::to_string(n));
  }
  agent.states.resize(n);
  for (size_t k = 0; k < n; ++k) {
    const json& row = states.value()[k];
    if (!row.is_array() || row.size() != 5) {
      states.At(k).Fail("must be a state [x, y, heading, vx, vy]");
    }
    AgentState& s = agent.states[k];
    s.x = NumberAt(states, k, 0);
    s.y = NumberAt(states, k, 1);
    s.heading = NumberAt(states, k, 2);
    s.vx = NumberAt(states, k, 3);
    s.vy = NumberAt(states, k, 4);
    if (flags[k] != '0' && flags[k] != '1') valid.Fail("must contain only '0' and '1'");
    s.valid = flags[k] == '1';
  }
  return agent;
}

VehicleParameters ReadVehicle(const Field& f) {
  f.CheckKeys({"width", "front_length", "rear_length", "wheel_base", "cog_position_from_rear_axle",
               "height", "max_steering_angle"});
  VehicleParameters v;
  v.width = f["width"].Positive();
  v.front_length = f["front_length"].Positive();
  v.rear_length = f["rear_length"].NonNegative();
  v.wheel_base = f["wheel_base"].Positive();
  v.cog_position_from_rear_axle = f["cog_position_from_rear_axle"].Number();
  v.height = f["height"].Positive();
  v.max_steering_angle = f["max_steering_angle"].Positive();
  return v;
}

EgoState ReadEgoState(const Field& f) {
  f.CheckKeys({"time", "x", "y", "heading", "vx", "vy", "ax", "ay", "yaw_rate", "yaw_acceleration",
               "steering_angle", "steering_rate"});
  std::array<double, 12> row;
  for (size_t i = 0; i < row.size(); ++i) {
    row[i] = f[scenario_io_internal::kEgoColumns[i]].Number();
  }
  return scenario_io_internal::EgoStateFromRow(row);
}

std::vector<EgoState> ReadExpertLog(const Field& f, const Frames& frames) {
  f.CheckKeys({"columns", "states"});
  const Field columns = f["columns"];
  columns.ArraySize(scenario_io_internal::kEgoColumns.size());
  for (size_t i = 0; i < scenario_io_internal::kEgoColumns.size(); ++i) {
    if (columns.At(i).String() != scenario_io_internal::kEgoColumns[i]) {
      columns.At(i).Fail(std::string("must be '") + scenario_io_internal::kEgoColumns[i] + "'");
    }
  }
  const Field states = f["states"];
  const size_t n = states.ArraySize();
  if (n != 0 && n != static_cast<size_t>(frames.num_frames)) {
    states.Fail("has " + std::to_string(n) + " states, expected num_frames = " +
                std::to_string(frames.num_frames) + " (or none)");
  }
  std::vector<EgoState> log(n);
  for (size_t k = 0; k < n; ++k) {
    const json& row = states.value()[k];
    if (!row.is_array() || row.size() != 12) states.At(k).Fail("must have the 12 columns");
    std::array<double, 12> values;
    for (size_t j = 0; j < 12; ++j) values[j] = NumberAt(states, k, j);
    log[k] = scenario_io_internal::EgoStateFromRow(values);
    if (k > 0 && !(log[k].time > log[k - 1].time)) {
      states.At(k).Fail("has time " + std::to_string(log[k].time) +
                        " not after the previous state's " + std::to_string(log[k - 1].time));
    }
  }
  return log;
}

Route ReadRoute(const Field& f, const std::set<int>& lane_ids) {
  f.CheckKeys({"lane_ids", "goal", "goal_region"});
  Route route;
  route.lane_ids = f["lane_ids"].Ints();
  CheckLaneRefs(f["lane_ids"], lane_ids, false);
  route.goal = f["goal"].Pose();
  const Field region = f["goal_region"];
  if (!region.value().is_null()) route.goal_region = ReadPolygon(region);
  return route;
}

void ReadHeader(const Field& root, Scenario* s) {
  const Field version = root["format_version"];
  if (version.Int() != Scenario::kFormatVersion) {
    version.Fail("is an unknown format version (this build reads version " +
                 std::to_string(Scenario::kFormatVersion) + ")");
  }
  root.CheckKeys({"format_version", "id", "type", "tags", "seed", "dt", "history_frames",
                  "num_frames", "map", "agents", "ego_vehicle", "ego_initial", "expert_log",
                  "route"});
  s->id = root["id"].String();
  if (s->id.empty()) root["id"].Fail("must not be empty");
  s->type = root["type"].String();
  const Field tags = root["tags"];
  for (size_t i = 0; i < tags.ArraySize(); ++i) s->tags.push_back(tags.At(i).String());
  s->seed = root["seed"].UInt64();
  s->dt = root["dt"].Positive();
  const Field history = root["history_frames"];
  s->history_frames = history.Int();
  if (s->history_frames < 0) history.Fail("must not be negative");
  const Field frames = root["num_frames"];
  s->num_frames = frames.Int();
  if (s->num_frames <= s->history_frames) {
    frames.Fail("must exceed history_frames = " + std::to_string(s->history_frames));
  }
}

}  // namespace

Scenario ScenarioFromJson(const json& json_value, const std::string& source) {
  const Field root(json_value, source, "");
  if (!json_value.is_object()) root.Fail("must be a scenario object");
  Scenario s;
  ReadHeader(root, &s);
  const Frames frames{s.num_frames};
  std::set<int> lane_ids;
  s.map = ReadMap(root["map"], frames, &lane_ids);
  const Field agents = root["agents"];
  std::set<int> agent_ids;
  for (size_t i = 0; i < agents.ArraySize(); ++i) {
    s.agents.push_back(ReadAgent(agents.At(i), frames));
    if (!agent_ids.insert(s.agents.back().id).second) agents.At(i)["id"].Fail("repeats an id");
  }
  s.ego_vehicle = ReadVehicle(root["ego_vehicle"]);
  s.ego_initial = ReadEgoState(root["ego_initial"]);
  s.expert_log = ReadExpertLog(root["expert_log"], frames);
  s.route = ReadRoute(root["route"], lane_ids);
  return s;
}

}  // namespace g2dp
