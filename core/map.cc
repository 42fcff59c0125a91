// Lanes, traffic lights and map queries (see map.h).
#include "core/map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/near_miss.h"

namespace g2dp {
namespace {

// Cost per radian of heading disagreement when choosing the nearest lane (m / rad).
constexpr double kHeadingCostPerRadian = 2.0;

const char* const kLightNames[] = {"unknown", "green", "yellow", "red"};

// Offsets every centreline point by `offset` along its local left normal.
std::vector<Vec2> OffsetCenterline(const Polyline& centerline, double offset) {
  std::vector<Vec2> out;
  const std::vector<Vec2>& pts = centerline.points();
  const std::vector<double>& s = centerline.arc_lengths();
  out.reserve(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    const double heading = centerline.HeadingAt(i + 1 < pts.size() ? s[i] : centerline.length());
    out.push_back(pts[i] + offset * Vec2(-std::sin(heading), std::cos(heading)));
  }
  return out;
}

}  // namespace

const char* TrafficLightStateToString(TrafficLightState state) {
  return kLightNames[static_cast<int>(state)];
}

TrafficLightState StringToTrafficLightState(const std::string& name) {
  std::vector<std::string> known;
  for (int i = 0; i < 4; ++i) {
    if (name == kLightNames[i]) return static_cast<TrafficLightState>(i);
    known.push_back(kLightNames[i]);
  }
  throw std::invalid_argument("unknown traffic light state '" + name + "'" +
                              DidYouMean(name, known) + "; known: " + JoinNames(known));
}

Polygon Lane::AsPolygon() const {
  std::vector<Vec2> left = left_boundary;
  std::vector<Vec2> right = right_boundary;
  if (left.empty() || right.empty()) {
    left = OffsetCenterline(centerline, 0.5 * width);
    right = OffsetCenterline(centerline, -0.5 * width);
  }
  Polygon polygon = left;
  polygon.insert(polygon.end(), right.rbegin(), right.rend());
  return polygon;
}

void Map::BuildIndex() {
  lane_index_.clear();
  lane_areas_.clear();
  lane_areas_.reserve(lanes.size());
  for (size_t i = 0; i < lanes.size(); ++i) {
    lane_index_[lanes[i].id] = static_cast<int>(i);
    LaneArea area;
    area.polygon = lanes[i].AsPolygon();
    if (!area.polygon.empty()) {
      area.min = area.max = area.polygon.front();
      for (const Vec2& p : area.polygon) {
        area.min = area.min.cwiseMin(p);
        area.max = area.max.cwiseMax(p);
      }
    }
    lane_areas_.push_back(std::move(area));
  }
}

const Lane* Map::FindLane(int id) const {
  const auto it = lane_index_.find(id);
  if (it != lane_index_.end() && it->second < static_cast<int>(lanes.size()) &&
      lanes[it->second].id == id) {
    return &lanes[it->second];
  }
  for (const Lane& lane : lanes) {  // index stale or not built
    if (lane.id == id) return &lane;
  }
  return nullptr;
}

std::vector<int> Map::LanesContaining(const Vec2& point) const {
  std::vector<int> ids;
  if (lane_areas_.size() != lanes.size()) {  // no index: compute polygons on the fly
    for (const Lane& lane : lanes) {
      if (Contains(lane.AsPolygon(), point)) ids.push_back(lane.id);
    }
    return ids;
  }
  constexpr double kEps = 1e-9;
  for (size_t i = 0; i < lanes.size(); ++i) {
    const LaneArea& area = lane_areas_[i];
    if (area.polygon.empty() || (point.array() < area.min.array() - kEps).any() ||
        (point.array() > area.max.array() + kEps).any()) {
      continue;
    }
    if (Contains(area.polygon, point)) ids.push_back(lanes[i].id);
  }
  return ids;
}

int Map::NearestLane(const Vec2& point, double heading, double max_distance) const {
  int best_id = -1;
  double best_cost = std::numeric_limits<double>::infinity();
  for (const Lane& lane : lanes) {
    if (lane.centerline.empty()) continue;
    const PolylineProjection proj = lane.centerline.Project(point);
    const double distance = std::abs(proj.lateral_offset);
    if (distance > max_distance) continue;
    const double cost =
        distance + kHeadingCostPerRadian * std::abs(WrapAngle(heading - proj.heading));
    if (cost < best_cost) {
      best_cost = cost;
      best_id = lane.id;
    }
  }
  return best_id;
}

bool Map::InDrivableArea(const Vec2& point) const {
  for (const Polygon& polygon : drivable_area) {
    if (Contains(polygon, point)) return true;
  }
  return false;
}

double Map::DistanceToDrivableArea(const Vec2& point) const {
  double best = std::numeric_limits<double>::infinity();
  for (const Polygon& polygon : drivable_area) {
    best = std::min(best, DistanceToPolygon(polygon, point));
    if (best == 0.0) break;
  }
  return best;
}

TrafficLightState Map::LightState(int lane_id, int frame) const {
  for (const TrafficLight& light : traffic_lights) {
    for (int id : light.lane_ids) {
      if (id != lane_id) continue;
      if (light.states.empty()) return TrafficLightState::kUnknown;
      const int last = static_cast<int>(light.states.size()) - 1;
      return light.states[std::clamp(frame, 0, last)];
    }
  }
  return TrafficLightState::kUnknown;
}

}  // namespace g2dp
