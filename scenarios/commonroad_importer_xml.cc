// XML access with file / line / element errors for the CommonRoad importer.
#include "scenarios/commonroad_importer_xml.h"

#include <cctype>
#include <cmath>
#include <cstdlib>

#include "scenarios/importer_common.h"
#include "scenarios/scenario_io.h"

namespace g2dp {
namespace commonroad_internal {

std::string Locate(const XmlFile& file, const pugi::xml_node& node) {
  std::string element = "<" + std::string(node.name());
  if (node.attribute("id")) element += " id=\"" + std::string(node.attribute("id").value()) + "\"";
  element += ">";
  return file.path + ":" + std::to_string(LineOfOffset(file.text, node.offset_debug())) + ": " +
         element;
}

void Fail(const XmlFile& file, const pugi::xml_node& node, const std::string& what) {
  throw ScenarioFormatError(Locate(file, node) + " " + what);
}

pugi::xml_node Child(const XmlFile& file, const pugi::xml_node& node, const char* name) {
  const pugi::xml_node child = node.child(name);
  if (!child) Fail(file, node, std::string("has no <") + name + ">");
  return child;
}

double Number(const XmlFile& file, const pugi::xml_node& node) {
  const char* text = node.child_value();
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  while (end != nullptr && *end != '\0' && std::isspace(static_cast<unsigned char>(*end))) ++end;
  if (end == text || *end != '\0' || !std::isfinite(value)) {
    Fail(file, node, std::string("is not a finite number: '") + text + "'");
  }
  return value;
}

int IntAttribute(const XmlFile& file, const pugi::xml_node& node, const char* name) {
  const pugi::xml_attribute attr = node.attribute(name);
  char* end = nullptr;
  const long value = attr ? std::strtol(attr.value(), &end, 10) : 0;
  if (!attr || end == attr.value() || *end != '\0') {
    Fail(file, node, std::string("needs an integer attribute ") + name);
  }
  return static_cast<int>(value);
}

Vec2 Point(const XmlFile& file, const pugi::xml_node& node) {
  return {Number(file, Child(file, node, "x")), Number(file, Child(file, node, "y"))};
}

std::vector<Vec2> Points(const XmlFile& file, const pugi::xml_node& node) {
  std::vector<Vec2> points;
  for (pugi::xml_node p : node.children("point")) points.push_back(Point(file, p));
  return points;
}

double ExactOrMid(const XmlFile& file, const pugi::xml_node& node) {
  if (pugi::xml_node exact = node.child("exact")) return Number(file, exact);
  return 0.5 * (Number(file, Child(file, node, "intervalStart")) +
                Number(file, Child(file, node, "intervalEnd")));
}

}  // namespace commonroad_internal

}  // namespace g2dp
