// Map geometry precomputation and point queries (see map_index.h).
#include "evaluation/map_index.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace g2dp {

MapIndex::MapIndex(const Map& map) : map_(&map) {
  lanes_.reserve(map.lanes.size());
  for (const Lane& lane : map.lanes) {
    LaneEntry entry;
    entry.id = lane.id;
    entry.is_connector = lane.is_connector;
    entry.area = IndexedPolygon(lane.AsPolygon());
    entry.lane = &lane;
    lanes_.push_back(std::move(entry));
  }
  for (size_t i = 0; i < lanes_.size(); ++i) id_to_index_.emplace_back(lanes_[i].id, int(i));
  std::sort(id_to_index_.begin(), id_to_index_.end());
  // Topology: successors of a lane plus predecessors named by the other side.
  for (size_t i = 0; i < lanes_.size(); ++i) {
    const Lane& lane = *lanes_[i].lane;
    for (int id : lane.successors) {
      const int j = IndexOf(id);
      if (j < 0) continue;
      lanes_[i].outgoing.push_back(j);
      lanes_[j].incoming.push_back(static_cast<int>(i));
    }
    for (int id : lane.predecessors) {
      const int j = IndexOf(id);
      if (j < 0) continue;
      lanes_[i].incoming.push_back(j);
      lanes_[j].outgoing.push_back(static_cast<int>(i));
    }
  }
  for (LaneEntry& entry : lanes_) {
    for (std::vector<int>* list : {&entry.incoming, &entry.outgoing}) {
      std::sort(list->begin(), list->end());
      list->erase(std::unique(list->begin(), list->end()), list->end());
    }
  }
  for (const TrafficLight& light : map.traffic_lights) {
    for (int id : light.lane_ids) {
      const int j = IndexOf(id);
      if (j >= 0) lanes_[j].has_traffic_light = true;
    }
  }
  // Roadblocks keyed by (kind, roadblock id); a lane without one is its own roadblock.
  std::map<std::int64_t, int> roadblock_of_key;
  for (size_t i = 0; i < lanes_.size(); ++i) {
    const Lane& lane = *lanes_[i].lane;
    const std::int64_t key =
        lane.roadblock_id >= 0 ? (std::int64_t(lane.is_connector ? 1 : 0) << 40) + lane.roadblock_id
                               : (std::int64_t(2) << 40) + lane.id;
    auto [it, inserted] = roadblock_of_key.emplace(key, int(roadblocks_.size()));
    if (inserted) {
      RoadblockEntry block;
      block.key = key;
      block.box = lanes_[i].area.bounds();
      roadblocks_.push_back(block);
    }
    RoadblockEntry& block = roadblocks_[it->second];
    block.members.push_back(static_cast<int>(i));
    const Aabb& box = lanes_[i].area.bounds();
    block.box.min_x = std::min(block.box.min_x, box.min_x);
    block.box.min_y = std::min(block.box.min_y, box.min_y);
    block.box.max_x = std::max(block.box.max_x, box.max_x);
    block.box.max_y = std::max(block.box.max_y, box.max_y);
    lanes_[i].roadblock = it->second;
  }
  for (const Intersection& inter : map.intersections) intersections_.emplace_back(inter.polygon);
  for (const Polygon& polygon : map.drivable_area) drivable_.emplace_back(polygon);
}

int MapIndex::IndexOf(int lane_id) const {
  const auto it = std::lower_bound(id_to_index_.begin(), id_to_index_.end(),
                                   std::make_pair(lane_id, std::numeric_limits<int>::min()));
  if (it == id_to_index_.end() || it->first != lane_id) return -1;
  return it->second;
}

bool MapIndex::LaneContains(int index, const Vec2& point) const {
  return lanes_[index].area.Contains(point);
}

double MapIndex::DistanceToLane(int index, const Vec2& point) const {
  return lanes_[index].area.DistanceTo(point);
}

void MapIndex::RouteObjectsAt(const Vec2& point, std::vector<int>* out) const {
  out->clear();
  for (size_t i = 0; i < lanes_.size(); ++i) {
    if (!lanes_[i].is_connector && LaneContains(static_cast<int>(i), point)) {
      out->push_back(static_cast<int>(i));
      return;
    }
  }
  for (size_t i = 0; i < lanes_.size(); ++i) {
    if (lanes_[i].is_connector && LaneContains(static_cast<int>(i), point)) {
      out->push_back(static_cast<int>(i));
    }
  }
}

void MapIndex::LanesAt(const Vec2& point, std::vector<int>* out) const {
  out->clear();
  for (size_t i = 0; i < lanes_.size(); ++i) {
    if (LaneContains(static_cast<int>(i), point)) out->push_back(static_cast<int>(i));
  }
}

bool MapIndex::RoadblockContains(int roadblock, const Vec2& point) const {
  const RoadblockEntry& block = roadblocks_[roadblock];
  if (!block.box.Contains(point, 1e-9)) return false;
  for (int member : block.members) {
    if (LaneContains(member, point)) return true;
  }
  return false;
}

bool MapIndex::InIntersection(const Vec2& point) const {
  for (const IndexedPolygon& area : intersections_) {
    if (area.Contains(point)) return true;
  }
  return false;
}

bool MapIndex::InDrivableArea(const Vec2& point) const {
  for (const IndexedPolygon& area : drivable_) {
    if (area.Contains(point)) return true;
  }
  return false;
}

double MapIndex::DistanceToDrivableArea(const Vec2& point) const {
  double best = std::numeric_limits<double>::infinity();
  for (const IndexedPolygon& area : drivable_) {
    const Aabb& box = area.bounds();
    const double dx = std::max({box.min_x - point.x(), 0.0, point.x() - box.max_x});
    const double dy = std::max({box.min_y - point.y(), 0.0, point.y() - box.max_y});
    if (std::hypot(dx, dy) >= best) continue;
    best = std::min(best, area.DistanceTo(point));
    if (best == 0.0) break;
  }
  return best;
}

}  // namespace g2dp
