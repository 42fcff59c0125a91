// MAP lanes of a TAF-BW .kml -> signal connections (see interaction_signals.h).
#include <cmath>
#include <cstdlib>
#include <pugixml.hpp>
#include <sstream>

#include "scenarios/importer_common.h"
#include "scenarios/interaction_signals.h"
#include "scenarios/scenario_io.h"

namespace g2dp {
namespace {

struct KmlFile {
  std::string path;
  std::string text;
  pugi::xml_document doc;
};

[[noreturn]] void Fail(const KmlFile& file, const pugi::xml_node& node, const std::string& what) {
  throw ScenarioFormatError(file.path + ":" +
                            std::to_string(LineOfOffset(file.text, node.offset_debug())) + ": <" +
                            node.name() + "> '" + node.child_value("name") + "' " + what);
}

// <ExtendedData><Data name="..."><value>text</value></Data>; "" when absent.
std::string DataValue(const pugi::xml_node& placemark, const char* name) {
  for (pugi::xml_node data : placemark.child("ExtendedData").children("Data")) {
    if (std::string(data.attribute("name").value()) == name) return data.child_value("value");
  }
  return "";
}

// "46, 64, 63" -> {46, 64, 63}; "" -> {}.
std::vector<int> IdList(const KmlFile& file, const pugi::xml_node& placemark, const char* name) {
  std::vector<int> ids;
  std::stringstream in(DataValue(placemark, name));
  std::string item;
  while (std::getline(in, item, ',')) {
    const size_t a = item.find_first_not_of(" \t\r\n");
    if (a == std::string::npos) continue;
    const std::string text = item.substr(a, item.find_last_not_of(" \t\r\n") - a + 1);
    char* end = nullptr;
    const long value = std::strtol(text.c_str(), &end, 10);
    if (*end != '\0' || std::abs(value) > 1000000000L) {
      Fail(file, placemark, std::string(name) + ": not an integer '" + text + "'");
    }
    ids.push_back(static_cast<int>(value));
  }
  return ids;
}

// "lon,lat[,alt] lon,lat[,alt] ..." projected around the recording origin.
std::vector<Vec2> LinePoints(const KmlFile& file, const pugi::xml_node& placemark,
                             const RecordingInfo& info) {
  const pugi::xml_node coords = placemark.child("LineString").child("coordinates");
  std::stringstream in(coords.child_value());
  std::vector<Vec2> points;
  std::string tuple;
  while (in >> tuple) {
    double lon = 0.0, lat = 0.0;
    char comma = 0;
    std::stringstream t(tuple);
    if (!(t >> lon >> comma >> lat) || comma != ',' || std::abs(lat) > 85.0 ||
        std::abs(lon) > 180.0) {
      Fail(file, placemark, "has a bad coordinate '" + tuple + "' (lon,lat[,alt] in degrees)");
    }
    points.push_back(ProjectLatLon(lat, lon, info.origin_lat, info.origin_lon));
  }
  if (points.size() < 2) Fail(file, placemark, "has a LineString with fewer than 2 points");
  return points;
}

}  // namespace

std::vector<SignalConnection> ReadSignalMap(const std::string& kml_path,
                                            const RecordingInfo& info) {
  KmlFile file;
  file.path = kml_path;
  file.text = ReadFileMaybeGzipped(kml_path);
  const pugi::xml_parse_result result = file.doc.load_buffer(file.text.data(), file.text.size());
  if (!result) {
    throw ScenarioFormatError(kml_path + ":" +
                              std::to_string(LineOfOffset(file.text, result.offset)) +
                              ": malformed XML: " + result.description());
  }
  if (!file.doc.child("kml")) throw ScenarioFormatError(kml_path + ": not a KML file (no <kml>)");
  std::map<int, std::vector<Vec2>> lines;
  struct Link {
    int source, sink, group;
  };
  std::vector<Link> links;
  for (const pugi::xpath_node& x : file.doc.select_nodes("//Placemark[LineString]")) {
    const pugi::xml_node placemark = x.node();
    const std::vector<int> source = IdList(file, placemark, "Source");
    if (source.size() != 1) Fail(file, placemark, "needs one Source lane id");
    const std::vector<int> sinks = IdList(file, placemark, "Sink");
    const std::vector<int> groups = IdList(file, placemark, "SignalGroup");
    if (sinks.size() != groups.size()) {
      Fail(file, placemark,
           "has " + std::to_string(sinks.size()) + " Sink ids but " +
               std::to_string(groups.size()) + " SignalGroup ids");
    }
    lines[source[0]] = LinePoints(file, placemark, info);
    for (size_t i = 0; i < sinks.size(); ++i) links.push_back({source[0], sinks[i], groups[i]});
  }
  std::vector<SignalConnection> out;
  for (const Link& l : links) {
    if (!lines.count(l.sink)) {
      throw ScenarioFormatError(kml_path + ": lane " + std::to_string(l.source) +
                                " leads into lane " + std::to_string(l.sink) +
                                ", which the file does not have");
    }
    out.push_back({l.source, l.sink, l.group, lines[l.source], lines[l.sink]});
  }
  return out;
}

}  // namespace g2dp
