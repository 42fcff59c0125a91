// PlannerInput at one frame of a recorded scenario (ego from the expert log, agents from the
// agent tracks), for building training samples and evaluating predictors offline.
#pragma once

#include "core/planner.h"

namespace g2dp {

// The input a planner would see at `frame` when the ego follows the expert log: the ego state is
// expert_log[frame] (ego_initial when the log is empty), ego_history and each agent's history
// cover up to `history_states` states ending at `frame` (invalid states where unobserved), agents
// are those valid at `frame`, and map / route / vehicle / scenario point into `scenario` (which
// must outlive the result). Throws std::out_of_range when frame is not a frame of the scenario.
PlannerInput LogPlannerInput(const Scenario& scenario, int frame, int history_states = 21);

}  // namespace g2dp
