// Lanelet2 OSM -> Map (see interaction_importer.h for the rules).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <numeric>
#include <pugixml.hpp>
#include <set>
#include <string>
#include <utility>

#include "scenarios/commonroad_importer_xml.h"
#include "scenarios/interaction_importer.h"
#include "scenarios/scenario_io.h"

namespace g2dp {
namespace {

constexpr double kEarthRadius = 6378137.0;  // m, as Lanelet2's projector
constexpr double kJoinTolerance = 0.3;      // m, bound end points that meet
constexpr double kCrossingAngle = kPi / 6;  // lanes crossing at more than this form a junction
constexpr double kJunctionLink = 10.0;      // m, crossing points this close join one junction
constexpr double kMaxMapRadius = 50e3;      // m, nodes farther from the origin are rejected
constexpr double kMaxBoundLength = 2e3;     // m, longer lanelet bounds are rejected
constexpr double kMaxVirtualGap = 4.0;      // m, a strip this narrow between virtual lines is road
constexpr double kMinVirtualGap = 0.3;      // m, narrower strips are left alone

struct OsmFile {
  std::string path;
  std::string text;
  pugi::xml_document doc;
};

[[noreturn]] void Fail(const OsmFile& file, const pugi::xml_node& node, const std::string& what) {
  throw ScenarioFormatError(file.path + ":" +
                            std::to_string(LineOfOffset(file.text, node.offset_debug())) + ": <" +
                            node.name() + " id='" + node.attribute("id").value() + "'> " + what);
}

std::string Tag(const pugi::xml_node& node, const char* key) {
  for (pugi::xml_node tag : node.children("tag")) {
    if (std::string(tag.attribute("k").value()) == key) return tag.attribute("v").value();
  }
  return "";
}

// A lanelet relation's bounds, aligned to the direction of travel.
struct RawLanelet {
  long id = 0;
  long left_way = 0, right_way = 0;
  bool left_reversed = false, right_reversed = false;
  std::vector<Vec2> left, right;
  std::string subtype;
};

double Cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Makes both bounds run the same way, then the way in which the left bound is on the left.
void AlignBounds(RawLanelet* l) {
  const double same =
      (l->left.front() - l->right.front()).norm() + (l->left.back() - l->right.back()).norm();
  const double crossed =
      (l->left.front() - l->right.back()).norm() + (l->left.back() - l->right.front()).norm();
  if (crossed < same) {
    std::reverse(l->right.begin(), l->right.end());
    l->right_reversed = true;
  }
  const Vec2 direction = (l->left.back() + l->right.back()) - (l->left.front() + l->right.front());
  const Vec2 mid_left = 0.5 * (l->left.front() + l->left.back());
  const Vec2 mid_right = 0.5 * (l->right.front() + l->right.back());
  if (Cross(direction, mid_left - mid_right) < 0.0) {
    std::reverse(l->left.begin(), l->left.end());
    std::reverse(l->right.begin(), l->right.end());
    l->left_reversed = !l->left_reversed;
    l->right_reversed = !l->right_reversed;
  }
}

// The attribute as a number in [lo, hi]: the whole text must parse (pugixml's as_double reads
// "4x9" as 4 and garbage as 0).
double Degrees(const OsmFile& file, const pugi::xml_node& node, const char* name, double lo,
               double hi) {
  const char* text = node.attribute(name).value();
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  if (end == text || *end != '\0' || !(value >= lo && value <= hi)) {
    Fail(file, node,
         std::string(name) + " '" + text + "' is not a number in [" + std::to_string(lo) + ", " +
             std::to_string(hi) + "]");
  }
  return value;
}

std::map<long, Vec2> ReadNodes(const OsmFile& file, const RecordingInfo& info) {
  std::map<long, Vec2> nodes;
  for (pugi::xml_node node : file.doc.child("osm").children("node")) {
    if (!node.attribute("lat") || !node.attribute("lon") || !node.attribute("id")) {
      Fail(file, node, "needs id, lat and lon");
    }
    const Vec2 p =
        ProjectLatLon(Degrees(file, node, "lat", -85.0, 85.0),
                      Degrees(file, node, "lon", -180.0, 180.0), info.origin_lat, info.origin_lon);
    // One recording's map spans a few km; a node far away is a broken coordinate (and would make
    // lanes thousands of km long, which the junction search walks metre by metre).
    if (!(p.norm() <= kMaxMapRadius)) {
      Fail(file, node,
           "lies " + std::to_string(p.norm() / 1000.0) +
               " km from the recording origin (more than " +
               std::to_string(kMaxMapRadius / 1000.0) + " km)");
    }
    nodes[node.attribute("id").as_llong()] = p;
  }
  return nodes;
}

// Way points by id; `virtual_ways` collects the ways tagged type=virtual (no marking on the road).
std::map<long, std::vector<Vec2>> ReadWays(const OsmFile& file, const std::map<long, Vec2>& nodes,
                                           std::set<long>* virtual_ways) {
  std::map<long, std::vector<Vec2>> ways;
  for (pugi::xml_node way : file.doc.child("osm").children("way")) {
    if (Tag(way, "type") == "virtual") virtual_ways->insert(way.attribute("id").as_llong());
    std::vector<Vec2>& points = ways[way.attribute("id").as_llong()];
    for (pugi::xml_node nd : way.children("nd")) {
      const auto it = nodes.find(nd.attribute("ref").as_llong());
      if (it == nodes.end())
        Fail(file, nd, std::string("refers to unknown node ") + nd.attribute("ref").value());
      points.push_back(it->second);
    }
  }
  return ways;
}

std::vector<RawLanelet> ReadLanelets(const OsmFile& file,
                                     const std::map<long, std::vector<Vec2>>& ways) {
  std::vector<RawLanelet> out;
  for (pugi::xml_node rel : file.doc.child("osm").children("relation")) {
    if (Tag(rel, "type") != "lanelet") continue;
    RawLanelet l;
    l.id = rel.attribute("id").as_llong();
    l.subtype = Tag(rel, "subtype");
    for (pugi::xml_node member : rel.children("member")) {
      const std::string role = member.attribute("role").value();
      if (role != "left" && role != "right") continue;
      const long ref = member.attribute("ref").as_llong();
      const auto it = ways.find(ref);
      if (it == ways.end()) Fail(file, member, "refers to unknown way " + std::to_string(ref));
      (role == "left" ? l.left_way : l.right_way) = ref;
      (role == "left" ? l.left : l.right) = it->second;
    }
    if (l.left.size() < 2 || l.right.size() < 2) Fail(file, rel, "needs left and right bounds");
    // A broken coordinate that stays within kMaxMapRadius still makes a bound kilometres long,
    // which the junction search walks metre by metre (165 s under ASan, found by the fuzzer).
    for (const std::vector<Vec2>* bound : {&l.left, &l.right}) {
      const double length = Polyline(*bound).length();
      if (!(length <= kMaxBoundLength)) {
        Fail(file, rel,
             "has a bound " + std::to_string(length) + " m long (more than " +
                 std::to_string(kMaxBoundLength) + " m)");
      }
    }
    AlignBounds(&l);
    out.push_back(std::move(l));
  }
  return out;
}

Polygon AreaOf(const RawLanelet& l) {
  Polygon polygon = l.left;
  polygon.insert(polygon.end(), l.right.rbegin(), l.right.rend());
  return polygon;
}

bool Meets(const RawLanelet& a, const RawLanelet& b) {
  return (a.left.back() - b.left.front()).norm() < kJoinTolerance &&
         (a.right.back() - b.right.front()).norm() < kJoinTolerance;
}

// Lanes with topology from the road lanelets (ids are renumbered 1..n in file order so that they
// fit an int; OSM ids are often large or negative).
void BuildLanes(const std::vector<const RawLanelet*>& roads, double speed_limit_mps, Map* map) {
  for (size_t i = 0; i < roads.size(); ++i) {
    Lane lane;
    if (!LaneFromBounds(static_cast<int>(i + 1), roads[i]->left, roads[i]->right, &lane)) continue;
    lane.speed_limit = speed_limit_mps;
    map->lanes.push_back(lane);
  }
  map->BuildIndex();
  for (size_t i = 0; i < roads.size(); ++i) {
    Lane* a = const_cast<Lane*>(map->FindLane(static_cast<int>(i + 1)));
    if (a == nullptr) continue;
    for (size_t j = 0; j < roads.size(); ++j) {
      Lane* b = const_cast<Lane*>(map->FindLane(static_cast<int>(j + 1)));
      if (i == j || b == nullptr) continue;
      if (Meets(*roads[i], *roads[j])) {
        a->successors.push_back(b->id);
        b->predecessors.push_back(a->id);
      }
      if (roads[i]->right_way == roads[j]->left_way &&
          roads[i]->right_reversed == roads[j]->left_reversed) {
        a->right_neighbor = b->id;
        b->left_neighbor = a->id;
      }
    }
  }
}

// Points where road lanes cross: centreline points (every 1 m) of one lane inside another lane
// whose heading differs by more than kCrossingAngle, widened by the lane's half width.
std::vector<Vec2> CrossingPoints(const Map& map) {
  std::vector<Vec2> points;
  for (const Lane& a : map.lanes) {
    const Polyline& c = a.centerline;
    for (double s = 0.0; s <= c.length(); s += 1.0) {
      const Pose2 pose = c.PoseAt(s);
      for (int id : map.LanesContaining(pose.position())) {
        const Lane* b = map.FindLane(id);
        if (id == a.id) continue;
        const double sb = b->centerline.Project(pose.position()).arc_length;
        if (std::abs(WrapAngle(b->centerline.HeadingAt(sb) - pose.heading)) < kCrossingAngle) {
          continue;
        }
        const Vec2 normal(-std::sin(pose.heading), std::cos(pose.heading));
        points.push_back(pose.position() + 0.5 * a.width * normal);
        points.push_back(pose.position() - 0.5 * a.width * normal);
        break;
      }
    }
  }
  return points;
}

// Strips of road between two road lanelets: where a virtual bound of one lanelet faces a virtual
// bound of another (not its own) within kMaxVirtualGap at both ends and more than kMinVirtualGap
// apart at one, nothing marks the strip between them off the road (k733's map leaves a 3 m lane
// of its south-west approach unmapped between two virtual lines, and the recorded cars drive in
// it): the strip (the two ways joined end to end) is drivable.
void AddVirtualGaps(const std::vector<const RawLanelet*>& roads, const std::set<long>& virtual_ways,
                    Map* map) {
  std::map<long, const std::vector<Vec2>*> bounds;
  std::set<std::pair<long, long>> own;
  for (const RawLanelet* l : roads) {
    if (virtual_ways.count(l->left_way)) bounds[l->left_way] = &l->left;
    if (virtual_ways.count(l->right_way)) bounds[l->right_way] = &l->right;
    own.insert(std::minmax(l->left_way, l->right_way));
  }
  for (auto a = bounds.begin(); a != bounds.end(); ++a) {
    for (auto b = std::next(a); b != bounds.end(); ++b) {
      if (own.count(std::minmax(a->first, b->first))) continue;
      const std::vector<Vec2>& p = *a->second;
      std::vector<Vec2> q = *b->second;
      if ((p.front() - q.back()).norm() + (p.back() - q.front()).norm() <
          (p.front() - q.front()).norm() + (p.back() - q.back()).norm()) {
        std::reverse(q.begin(), q.end());
      }
      const double g0 = (p.front() - q.front()).norm(), g1 = (p.back() - q.back()).norm();
      if (std::max(g0, g1) > kMaxVirtualGap || std::max(g0, g1) <= kMinVirtualGap) continue;
      Polygon strip = p;
      strip.insert(strip.end(), q.rbegin(), q.rend());
      map->drivable_area.push_back(strip);
    }
  }
}

// Junctions: crossing points grouped by single linkage (kJunctionLink), each group's convex hull
// an intersection area that is also drivable (Lanelet2 maps cover only the lanes' paths through
// a junction, nuPlan's drivable area includes the junction box).
void AddJunctions(Map* map) {
  map->BuildIndex();
  const std::vector<Vec2> points = CrossingPoints(*map);
  std::vector<int> group(points.size());
  std::iota(group.begin(), group.end(), 0);
  const std::function<int(int)> root = [&](int i) {
    return group[i] == i ? i : group[i] = root(group[i]);
  };
  for (size_t i = 0; i < points.size(); ++i) {
    for (size_t j = i + 1; j < points.size(); ++j) {
      if ((points[i] - points[j]).norm() < kJunctionLink) group[root(i)] = root(j);
    }
  }
  std::map<int, std::vector<Vec2>> groups;
  for (size_t i = 0; i < points.size(); ++i) groups[root(i)].push_back(points[i]);
  for (auto& [id, members] : groups) {
    if (members.size() < 3) continue;
    const Polygon hull = commonroad_internal::ConvexHull(std::move(members));
    if (hull.size() < 3) continue;
    map->intersections.push_back({static_cast<int>(map->intersections.size() + 1), hull});
    map->drivable_area.push_back(hull);
  }
}

}  // namespace

Vec2 ProjectLatLon(double lat, double lon, double origin_lat, double origin_lon) {
  const double deg = kPi / 180.0;
  const double scale = std::cos(origin_lat * deg);
  const auto mercator_y = [&](double phi) {
    return std::log(std::tan(kPi / 4.0 + phi * deg / 2.0));
  };
  return {scale * kEarthRadius * (lon - origin_lon) * deg,
          scale * kEarthRadius * (mercator_y(lat) - mercator_y(origin_lat))};
}

Map ReadLanelet2Map(const std::string& osm_path, const RecordingInfo& info) {
  OsmFile file;
  file.path = osm_path;
  file.text = ReadFileMaybeGzipped(osm_path);
  const pugi::xml_parse_result result = file.doc.load_buffer(file.text.data(), file.text.size());
  if (!result) {
    throw ScenarioFormatError(osm_path + ":" +
                              std::to_string(LineOfOffset(file.text, result.offset)) +
                              ": malformed XML: " + result.description());
  }
  if (!file.doc.child("osm")) throw ScenarioFormatError(osm_path + ": not an OSM file (no <osm>)");
  for (pugi::xml_node child : file.doc.child("osm").children()) {
    const std::string name = child.name();
    if (child.type() == pugi::node_element && name != "node" && name != "way" &&
        name != "relation" && name != "bounds") {
      Fail(file, child, "is an unknown element");
    }
  }
  std::set<long> virtual_ways;
  const std::vector<RawLanelet> lanelets =
      ReadLanelets(file, ReadWays(file, ReadNodes(file, info), &virtual_ways));
  Map map;
  std::vector<const RawLanelet*> roads;
  for (const RawLanelet& l : lanelets) {
    if (l.subtype == "crosswalk") {
      map.crosswalks.push_back({static_cast<int>(map.crosswalks.size() + 1), AreaOf(l)});
    } else if (l.subtype == "walkway" || l.subtype == "bikelane") {
      map.walkways.push_back({static_cast<int>(map.walkways.size() + 1), AreaOf(l)});
    } else {
      roads.push_back(&l);
    }
  }
  if (roads.empty()) throw ScenarioFormatError(osm_path + ": the map has no road lanelets");
  BuildLanes(roads, info.speed_limit_mps, &map);
  AssignRoadblocks(&map);
  SetDrivableAreaFromLanes(&map);
  AddJunctions(&map);
  AddVirtualGaps(roads, virtual_ways, &map);
  map.BuildIndex();
  return map;
}

}  // namespace g2dp
