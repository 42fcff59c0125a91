// Scenario and planner-input helpers (see scenario.h, planner.h).
#include "core/scenario.h"

#include <algorithm>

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

TrafficLightState PlannerInput::LightState(int lane_id) const {
  return map ? map->LightState(lane_id, frame) : TrafficLightState::kUnknown;
}

}  // namespace g2dp
