#include "occupancy/map_lookup.h"

#include <vector>

namespace g2dp {

const Lane* FindLaneById(const Map& map, int id) {
  const Lane* lane = map.FindLane(id);
  if (lane != nullptr && lane->id == id) return lane;
  for (const Lane& candidate : map.lanes) {
    if (candidate.id == id) return &candidate;
  }
  return nullptr;
}

Polyline RouteCenterline(const Map& map, const Route& route) {
  std::vector<Vec2> points;
  for (int id : route.lane_ids) {
    const Lane* lane = FindLaneById(map, id);
    if (lane == nullptr) continue;
    for (const Vec2& p : lane->centerline.points()) {
      if (points.empty() || (points.back() - p).norm() > 1e-6) points.push_back(p);
    }
  }
  return Polyline(std::move(points));
}

}  // namespace g2dp
