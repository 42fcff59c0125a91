// Agents, vehicle parameters and ego state (see agent.h).
#include "core/agent.h"

#include <cmath>
#include <stdexcept>

#include "core/near_miss.h"

namespace g2dp {
namespace {
const char* const kAgentTypeNames[] = {"vehicle", "pedestrian", "bicycle", "static_object"};
}  // namespace

const char* AgentTypeToString(AgentType type) { return kAgentTypeNames[static_cast<int>(type)]; }

AgentType StringToAgentType(const std::string& name) {
  std::vector<std::string> known;
  for (int i = 0; i < 4; ++i) {
    if (name == kAgentTypeNames[i]) return static_cast<AgentType>(i);
    known.push_back(kAgentTypeNames[i]);
  }
  throw std::invalid_argument("unknown agent type '" + name + "'" + DidYouMean(name, known) +
                              "; known: " + JoinNames(known));
}

double AgentState::speed() const { return std::hypot(vx, vy); }

bool Agent::ValidAt(int frame) const {
  return frame >= 0 && frame < static_cast<int>(states.size()) && states[frame].valid;
}

OrientedBox Agent::BoxAt(int frame) const {
  const AgentState& s = states.at(frame);
  return OrientedBox{s.position(), s.heading, length, width};
}

OrientedBox VehicleParameters::BoxAt(const Pose2& rear_axle) const {
  const Pose2 center = AdvanceAlongHeading(rear_axle, rear_axle_to_center());
  return OrientedBox{center.position(), center.heading, length(), width};
}

double EgoState::speed() const { return std::hypot(vx, vy); }

}  // namespace g2dp
