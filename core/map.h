// The road map: lanes (centreline, boundaries, width, speed limit, topology), lane connectors
// through intersections, crosswalks, walkways, pick-up / drop-off zones, drivable-area polygons
// and per-lane traffic-light states.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry.h"

namespace g2dp {

enum class TrafficLightState { kUnknown, kGreen, kYellow, kRed };
const char* TrafficLightStateToString(TrafficLightState state);
// Throws std::invalid_argument naming the value when it is not one of the names above.
TrafficLightState StringToTrafficLightState(const std::string& name);

// A lane or, when `is_connector`, a lane connector through an intersection. Lanes that run side by
// side in one direction form a roadblock (`roadblock_id`), as in nuPlan.
struct Lane {
  int id = -1;
  Polyline centerline;
  std::vector<Vec2> left_boundary;
  std::vector<Vec2> right_boundary;
  double width = 3.5;        // m
  double speed_limit = 0.0;  // m/s; 0 means unknown
  std::vector<int> predecessors;
  std::vector<int> successors;
  int left_neighbor = -1;  // adjacent lane in the same direction, -1 if none
  int right_neighbor = -1;
  bool is_connector = false;
  int roadblock_id = -1;
  int intersection_id = -1;  // for connectors: the intersection they cross, -1 otherwise

  // The lane's area: left boundary followed by the reversed right boundary.
  Polygon AsPolygon() const;
};

struct Crosswalk {
  int id = -1;
  Polygon polygon;
};

struct Intersection {
  int id = -1;
  Polygon polygon;
};

// A walkway (sidewalk) where pedestrians may be outside the drivable area.
struct Walkway {
  int id = -1;
  Polygon polygon;
};

// A pick-up / drop-off zone: a kerbside area where vehicles may stop to load and unload (nuPlan's
// PUDO map layer; the traversing_pickup_dropoff scenario type is defined by it).
struct PickupZone {
  int id = -1;
  Polygon polygon;
};

// A traffic light controls the lanes (usually connectors) it names; its state is given per
// scenario frame (index 0 = first history frame, see Scenario).
struct TrafficLight {
  int id = -1;
  std::vector<int> lane_ids;
  Vec2 stop_line_center = Vec2::Zero();  // where vehicles stop on red
  double stop_line_heading = 0.0;
  std::vector<TrafficLightState> states;  // one per frame
};

class Map {
 public:
  std::vector<Lane> lanes;
  std::vector<Crosswalk> crosswalks;
  std::vector<Intersection> intersections;
  std::vector<Walkway> walkways;
  std::vector<PickupZone> pickup_zones;
  std::vector<Polygon> drivable_area;  // union of these polygons is drivable
  std::vector<TrafficLight> traffic_lights;

  // Rebuilds the id -> index table and caches each lane's polygon and bounding box (used by
  // LanesContaining); call after editing `lanes`. Without it (or after adding / removing lanes)
  // queries fall back to computing polygons on the fly.
  void BuildIndex();
  // Lane by id; nullptr when unknown.
  const Lane* FindLane(int id) const;
  // Lanes / connectors whose polygon contains the point.
  std::vector<int> LanesContaining(const Vec2& point) const;
  // The lane whose centreline is closest to the point (within max_distance), preferring lanes whose
  // heading agrees with `heading`; -1 when none.
  int NearestLane(const Vec2& point, double heading, double max_distance = 5.0) const;
  bool InDrivableArea(const Vec2& point) const;
  double DistanceToDrivableArea(const Vec2& point) const;
  // Traffic-light state of a lane at a frame; kUnknown when no light controls it.
  TrafficLightState LightState(int lane_id, int frame) const;

 private:
  struct LaneArea {
    Polygon polygon;
    Vec2 min = Vec2::Zero();  // axis-aligned bounding box
    Vec2 max = Vec2::Zero();
  };
  std::map<int, int> lane_index_;
  std::vector<LaneArea> lane_areas_;  // parallel to `lanes` after BuildIndex
};

}  // namespace g2dp
