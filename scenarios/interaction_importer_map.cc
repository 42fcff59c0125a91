// Lanelet2 OSM -> Map (see interaction_importer.h for the rules).
#include <cmath>
#include <map>
#include <pugixml.hpp>
#include <string>

#include "scenarios/interaction_importer.h"
#include "scenarios/scenario_io.h"

namespace g2dp {
namespace {

constexpr double kEarthRadius = 6378137.0;  // m, as Lanelet2's projector
constexpr double kJoinTolerance = 0.3;      // m, bound end points that meet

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

std::map<long, Vec2> ReadNodes(const OsmFile& file, const RecordingInfo& info) {
  std::map<long, Vec2> nodes;
  for (pugi::xml_node node : file.doc.child("osm").children("node")) {
    const pugi::xml_attribute lat = node.attribute("lat");
    const pugi::xml_attribute lon = node.attribute("lon");
    if (!lat || !lon || !node.attribute("id")) Fail(file, node, "needs id, lat and lon");
    nodes[node.attribute("id").as_llong()] =
        ProjectLatLon(lat.as_double(), lon.as_double(), info.origin_lat, info.origin_lon);
  }
  return nodes;
}

std::map<long, std::vector<Vec2>> ReadWays(const OsmFile& file, const std::map<long, Vec2>& nodes) {
  std::map<long, std::vector<Vec2>> ways;
  for (pugi::xml_node way : file.doc.child("osm").children("way")) {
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
void BuildLanes(const std::vector<const RawLanelet*>& roads, Map* map) {
  for (size_t i = 0; i < roads.size(); ++i) {
    Lane lane;
    if (!LaneFromBounds(static_cast<int>(i + 1), roads[i]->left, roads[i]->right, &lane)) continue;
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
  const std::vector<RawLanelet> lanelets =
      ReadLanelets(file, ReadWays(file, ReadNodes(file, info)));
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
  BuildLanes(roads, &map);
  AssignRoadblocks(&map);
  SetDrivableAreaFromLanes(&map);
  map.BuildIndex();
  return map;
}

}  // namespace g2dp
