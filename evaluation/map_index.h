// Precomputed map geometry for the metrics, the IDM agents and the baseline planners: lane and
// connector polygons with bounding boxes, topology by index, roadblocks, intersections and the
// drivable area, so that the per-step point queries allocate nothing.
#pragma once

#include <cstdint>
#include <vector>

#include "core/map.h"

namespace g2dp {

// One lane or lane connector ("route object" in nuPlan's terms), addressed by its index.
struct LaneEntry {
  int id = -1;
  bool is_connector = false;
  IndexedPolygon area = IndexedPolygon(Polygon{});  // the lane's polygon and its bounding box
  int roadblock = -1;                               // index into MapIndex::roadblocks()
  std::vector<int> incoming;                        // indices of predecessor lanes
  std::vector<int> outgoing;                        // indices of successor lanes
  bool has_traffic_light = false;
  const Lane* lane = nullptr;  // the map's lane (centreline = nuPlan baseline)
};

// A roadblock (lanes side by side) or roadblock connector: the union of its members' polygons.
// Lanes without a roadblock id form a roadblock of their own.
struct RoadblockEntry {
  std::int64_t key = 0;
  std::vector<int> members;  // lane indices
  Aabb box;
};

class MapIndex {
 public:
  explicit MapIndex(const Map& map);

  const Map& map() const { return *map_; }
  const std::vector<LaneEntry>& lanes() const { return lanes_; }
  const LaneEntry& lane(int index) const { return lanes_[index]; }
  const std::vector<RoadblockEntry>& roadblocks() const { return roadblocks_; }
  // Index of the lane with this id, -1 when unknown.
  int IndexOf(int lane_id) const;

  // Whether lane `index`'s polygon contains the point (boundary counts).
  bool LaneContains(int index, const Vec2& point) const;
  // Distance from the point to lane `index`'s polygon (0 inside).
  double DistanceToLane(int index, const Vec2& point) const;
  // nuPlan's map search for a route object: the first LANE containing the point, else every
  // LANE_CONNECTOR containing it (possibly none). Writes lane indices to `out` (cleared first).
  void RouteObjectsAt(const Vec2& point, std::vector<int>* out) const;
  // Every lane and connector containing the point.
  void LanesAt(const Vec2& point, std::vector<int>* out) const;
  bool RoadblockContains(int roadblock, const Vec2& point) const;

  bool InIntersection(const Vec2& point) const;
  bool InDrivableArea(const Vec2& point) const;
  bool has_drivable_area() const { return !drivable_.empty(); }
  // Distance to the nearest drivable-area polygon (+inf when there is none).
  double DistanceToDrivableArea(const Vec2& point) const;

 private:
  const Map* map_;
  std::vector<LaneEntry> lanes_;
  std::vector<RoadblockEntry> roadblocks_;
  std::vector<std::pair<int, int>> id_to_index_;  // sorted (id, index)
  std::vector<IndexedPolygon> intersections_;
  std::vector<IndexedPolygon> drivable_;
};

}  // namespace g2dp
