// Scenario and planner-input helpers (see scenario.h, planner.h).
#include "core/scenario.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/planner.h"

namespace g2dp {

bool Scenario::HasTag(const std::string& tag) const {
  return std::find(tags.begin(), tags.end(), tag) != tags.end();
}

const Agent* Scenario::FindAgent(int agent_id) const {
  for (const Agent& agent : agents) {
    if (agent.id == agent_id) return &agent;
  }
  return nullptr;
}

namespace {

// The successor of `lane` that continues it most nearly straight on; nullptr when none is known
// or every known one is in `visited`.
const Lane* StraightestSuccessor(const Map& map, const Lane& lane, const std::set<int>& visited) {
  const double end_heading = lane.centerline.HeadingAt(lane.centerline.length());
  const Lane* best = nullptr;
  double best_turn = 0.0;
  for (int id : lane.successors) {
    const Lane* next = map.FindLane(id);
    if (next == nullptr || next->centerline.empty() || visited.count(id)) continue;
    const double turn = std::abs(WrapAngle(next->centerline.HeadingAt(0.0) - end_heading));
    if (best == nullptr || turn < best_turn) {
      best = next;
      best_turn = turn;
    }
  }
  return best;
}

}  // namespace

Route ContinuedRoute(const Map& map, const Route& route, double length) {
  Route out = route;
  if (length <= 0.0 || route.lane_ids.empty()) return out;
  const Lane* lane = map.FindLane(route.lane_ids.back());
  if (lane == nullptr || lane->centerline.empty()) return out;
  std::set<int> visited(route.lane_ids.begin(), route.lane_ids.end());
  double appended = 0.0;
  while (appended < length) {
    lane = StraightestSuccessor(map, *lane, visited);
    if (lane == nullptr) break;
    out.lane_ids.push_back(lane->id);
    visited.insert(lane->id);
    appended += lane->centerline.length();
  }
  return out;
}

TrafficLightState PlannerInput::LightState(int lane_id) const {
  return map ? map->LightState(lane_id, frame) : TrafficLightState::kUnknown;
}

}  // namespace g2dp
