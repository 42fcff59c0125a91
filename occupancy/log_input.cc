#include "occupancy/log_input.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace g2dp {

PlannerInput LogPlannerInput(const Scenario& scenario, int frame, int history_states) {
  if (frame < 0 || frame >= scenario.num_frames) {
    throw std::out_of_range("LogPlannerInput: frame " + std::to_string(frame) + " outside [0, " +
                            std::to_string(scenario.num_frames) + ") of scenario '" + scenario.id +
                            "'");
  }
  PlannerInput input;
  input.frame = frame;
  input.time = scenario.TimeOf(frame);
  input.map = &scenario.map;
  input.route = &scenario.route;
  input.vehicle = &scenario.ego_vehicle;
  input.scenario = &scenario;
  const int first = std::max(0, frame - history_states + 1);
  if (scenario.has_expert_log() && frame < static_cast<int>(scenario.expert_log.size())) {
    input.ego = scenario.expert_log[frame];
    input.ego_history.assign(scenario.expert_log.begin() + first,
                             scenario.expert_log.begin() + frame + 1);
  } else {
    input.ego = scenario.ego_initial;
    input.ego_history = {scenario.ego_initial};
  }
  for (const Agent& agent : scenario.agents) {
    if (!agent.ValidAt(frame)) continue;
    ObservedAgent observed;
    observed.id = agent.id;
    observed.type = agent.type;
    observed.length = agent.length;
    observed.width = agent.width;
    observed.history.assign(agent.states.begin() + first, agent.states.begin() + frame + 1);
    input.agents.push_back(std::move(observed));
  }
  return input;
}

}  // namespace g2dp
