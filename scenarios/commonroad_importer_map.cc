// CommonRoad lanelet network -> Map (see commonroad_importer.h for the rules).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>

#include "scenarios/commonroad_importer_xml.h"
#include "scenarios/importer_common.h"
#include "scenarios/scenario_io.h"

namespace g2dp {
namespace commonroad_internal {
namespace {

// Speed-limit sign ids: US MUTCD R2-1 and German StVO 274 (CommonRoad stores the value in m/s).
bool IsSpeedLimitSign(const std::string& id) { return id == "R2-1" || id == "274"; }

std::map<int, double> ReadSpeedSigns(const XmlFile& file) {
  std::map<int, double> limits;
  for (pugi::xml_node sign : file.doc.child("commonRoad").children("trafficSign")) {
    for (pugi::xml_node element : sign.children("trafficSignElement")) {
      const std::string id = element.child_value("trafficSignID");
      if (!IsSpeedLimitSign(id)) continue;
      limits[IntAttribute(file, sign, "id")] =
          Number(file, Child(file, element, "additionalValue"));
    }
  }
  return limits;
}

int RefOf(const XmlFile& file, const pugi::xml_node& node) {
  return IntAttribute(file, node, "ref");
}

// One lanelet; `refs` collects its traffic-light references.
Lane ReadLanelet(const XmlFile& file, const pugi::xml_node& node,
                 const std::map<int, double>& sign_limits, std::vector<int>* light_refs) {
  Lane lane;
  const int id = IntAttribute(file, node, "id");
  if (!LaneFromBounds(id, Points(file, Child(file, node, "leftBound")),
                      Points(file, Child(file, node, "rightBound")), &lane)) {
    Fail(file, node, "has degenerate bounds (fewer than 2 distinct points)");
  }
  for (pugi::xml_node n : node.children("predecessor")) lane.predecessors.push_back(RefOf(file, n));
  for (pugi::xml_node n : node.children("successor")) lane.successors.push_back(RefOf(file, n));
  for (const char* side : {"adjacentLeft", "adjacentRight"}) {
    const pugi::xml_node n = node.child(side);
    if (!n || std::string(n.attribute("drivingDir").value()) != "same") continue;
    (side[8] == 'L' ? lane.left_neighbor : lane.right_neighbor) = RefOf(file, n);
  }
  if (pugi::xml_node limit = node.child("speedLimit")) lane.speed_limit = Number(file, limit);
  for (pugi::xml_node n : node.children("trafficSignRef")) {
    const auto it = sign_limits.find(RefOf(file, n));
    if (it != sign_limits.end()) lane.speed_limit = it->second;
  }
  for (pugi::xml_node n : node.children("trafficLightRef")) light_refs->push_back(RefOf(file, n));
  return lane;
}

// Drops references to lanelets that the file does not define.
void DropDanglingRefs(Map* map) {
  std::set<int> ids;
  for (const Lane& lane : map->lanes) ids.insert(lane.id);
  auto known = [&](int id) { return ids.count(id) > 0; };
  for (Lane& lane : map->lanes) {
    auto prune = [&](std::vector<int>* refs) {
      refs->erase(std::remove_if(refs->begin(), refs->end(), [&](int id) { return !known(id); }),
                  refs->end());
    };
    prune(&lane.predecessors);
    prune(&lane.successors);
    if (!known(lane.left_neighbor)) lane.left_neighbor = -1;
    if (!known(lane.right_neighbor)) lane.right_neighbor = -1;
  }
}

void ReadIntersections(const XmlFile& file, Map* map) {
  map->BuildIndex();
  for (pugi::xml_node node : file.doc.child("commonRoad").children("intersection")) {
    const int id = IntAttribute(file, node, "id");
    std::vector<Vec2> points;
    for (pugi::xml_node incoming : node.children("incoming")) {
      for (const char* kind : {"successorsLeft", "successorsStraight", "successorsRight"}) {
        for (pugi::xml_node ref : incoming.children(kind)) {
          Lane* lane = const_cast<Lane*>(map->FindLane(RefOf(file, ref)));
          if (lane == nullptr) continue;
          lane->is_connector = true;
          lane->intersection_id = id;
          const Polygon area = lane->AsPolygon();
          points.insert(points.end(), area.begin(), area.end());
        }
      }
    }
    if (points.size() >= 3) map->intersections.push_back({id, ConvexHull(points)});
  }
}

TrafficLightState ColorState(const std::string& color) {
  if (color == "green") return TrafficLightState::kGreen;
  if (color == "yellow") return TrafficLightState::kYellow;
  if (color == "red" || color == "redYellow") return TrafficLightState::kRed;
  return TrafficLightState::kUnknown;  // inactive
}

// States at frames 0..num_frames-1 from the light's cycle: the phase at time step t is
// (t - timeOffset) mod (sum of durations).
std::vector<TrafficLightState> CycleStates(const XmlFile& file, const pugi::xml_node& light,
                                           int num_frames, int first_step_frame) {
  std::vector<std::pair<int, TrafficLightState>> cycle;
  int total = 0;
  const pugi::xml_node node = light.child("cycle");
  for (pugi::xml_node element : node.children("cycleElement")) {
    const int duration =
        static_cast<int>(std::lround(Number(file, Child(file, element, "duration"))));
    if (duration <= 0) Fail(file, element, "has a non-positive duration");
    cycle.push_back({duration, ColorState(element.child_value("color"))});
    total += duration;
  }
  const bool active = std::string(light.child_value("active")) != "false";
  std::vector<TrafficLightState> states(num_frames, TrafficLightState::kUnknown);
  if (total == 0 || !active) return states;
  const int offset = node.child("timeOffset")
                         ? static_cast<int>(std::lround(Number(file, node.child("timeOffset"))))
                         : 0;
  for (int k = 0; k < num_frames; ++k) {
    int phase = ((k - first_step_frame - offset) % total + total) % total;
    for (const auto& [duration, state] : cycle) {
      if (phase < duration) {
        states[k] = state;
        break;
      }
      phase -= duration;
    }
  }
  return states;
}

void ReadTrafficLights(const XmlFile& file, const std::map<int, std::vector<int>>& light_lanes,
                       int num_frames, int first_step_frame, Map* map) {
  map->BuildIndex();
  for (pugi::xml_node node : file.doc.child("commonRoad").children("trafficLight")) {
    const int id = IntAttribute(file, node, "id");
    const auto it = light_lanes.find(id);
    if (it == light_lanes.end()) continue;  // controls no lanelet
    TrafficLight light;
    light.id = id;
    for (int lane_id : it->second) {
      light.lane_ids.push_back(lane_id);
      for (int next : map->FindLane(lane_id)->successors) light.lane_ids.push_back(next);
    }
    const Lane* first = map->FindLane(it->second.front());
    light.stop_line_center = first->centerline.points().back();
    light.stop_line_heading = first->centerline.HeadingAt(first->centerline.length());
    light.states = CycleStates(file, node, num_frames, first_step_frame);
    map->traffic_lights.push_back(light);
  }
}

}  // namespace

Polygon ConvexHull(std::vector<Vec2> points) {
  std::sort(points.begin(), points.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto cross = [](const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  Polygon hull(2 * points.size());
  size_t k = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  for (size_t i = points.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k > 0 ? k - 1 : 0);
  return hull;
}

Map ReadCommonRoadMap(const XmlFile& file, int num_frames, int first_step_frame) {
  Map map;
  const std::map<int, double> sign_limits = ReadSpeedSigns(file);
  std::map<int, std::vector<int>> light_lanes;  // light id -> lanelets that reference it
  std::set<int> ids;
  for (pugi::xml_node node : file.doc.child("commonRoad").children("lanelet")) {
    std::vector<int> light_refs;
    map.lanes.push_back(ReadLanelet(file, node, sign_limits, &light_refs));
    if (!ids.insert(map.lanes.back().id).second) Fail(file, node, "repeats a lanelet id");
    for (int light : light_refs) light_lanes[light].push_back(map.lanes.back().id);
  }
  if (map.lanes.empty()) {
    Fail(file, file.doc.child("commonRoad"), "has no lanelets");
  }
  DropDanglingRefs(&map);
  AssignRoadblocks(&map);
  SetDrivableAreaFromLanes(&map);
  ReadIntersections(file, &map);
  ReadTrafficLights(file, light_lanes, num_frames, first_step_frame, &map);
  map.BuildIndex();
  return map;
}

}  // namespace commonroad_internal
}  // namespace g2dp
