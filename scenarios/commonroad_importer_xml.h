// Internal to the CommonRoad importer: XML access whose errors name the file, the line and the
// element, and the map part of the import.
#pragma once

#include <pugixml.hpp>
#include <string>
#include <vector>

#include "core/map.h"

namespace g2dp {
namespace commonroad_internal {

// A parsed CommonRoad file.
struct XmlFile {
  std::string path;
  std::string text;  // the (inflated) file, for line numbers
  pugi::xml_document doc;
  std::string version;  // commonRoadVersion: "2018b" or "2020a"
};

// "<path>:<line>: <element id=...>" of `node`.
std::string Locate(const XmlFile& file, const pugi::xml_node& node);
// Throws ScenarioFormatError "<path>:<line>: <element id=...> <what>".
[[noreturn]] void Fail(const XmlFile& file, const pugi::xml_node& node, const std::string& what);

// The child `name` (required).
pugi::xml_node Child(const XmlFile& file, const pugi::xml_node& node, const char* name);
// The element's text as a finite number.
double Number(const XmlFile& file, const pugi::xml_node& node);
// Attribute `name` as an int (required).
int IntAttribute(const XmlFile& file, const pugi::xml_node& node, const char* name);
// <x>..</x><y>..</y> under `node`.
Vec2 Point(const XmlFile& file, const pugi::xml_node& node);
// All <point> children.
std::vector<Vec2> Points(const XmlFile& file, const pugi::xml_node& node);
// <exact>v</exact>, or the midpoint of <intervalStart>/<intervalEnd>.
double ExactOrMid(const XmlFile& file, const pugi::xml_node& node);

// Lanelets (lanes, neighbours, speed limits, roadblocks, drivable area), intersections
// (connectors and their convex-hull polygons) and traffic lights with states for frames
// 0..num_frames-1, where frame k is CommonRoad time step k - first_step_frame.
Map ReadCommonRoadMap(const XmlFile& file, int num_frames, int first_step_frame);

// Convex hull (counter-clockwise, Andrew's monotone chain).
Polygon ConvexHull(std::vector<Vec2> points);

}  // namespace commonroad_internal
}  // namespace g2dp
