// How much the plan changes from one planning call to the next in a closed-loop run: for calls
// k = 1 .. K - 1 and a look-ahead h, the distance between the two consecutive plans' positions at
// the same time,
//   d_k(h) = | p_k(t_k + h) - p_{k-1}(t_k + h) |,  t_k = start time of plan k,
// over the pairs where both plans reach t_k + h. A planner that keeps its intent moves its plan
// only as the scene does (IDM: ~0.01 m at h = 1 s); a sampler that draws a new sample each call
// scatters it (docs/recorded_data.md).
#pragma once

#include <vector>

#include "evaluation/simulation_log.h"

namespace g2dp {

struct PlanChange {
  int pairs = 0;          // consecutive plan pairs that both reach t_k + h
  double median_m = 0.0;  // median of d_k(h) (0 without pairs)
  double p90_m = 0.0;     // order statistic at floor(0.9 (pairs - 1))
};

PlanChange MeasurePlanChange(const SimulationLog& log, double lookahead_s);

// How smooth each plan is in time: the largest acceleration its positions imply,
//   a_k = max_{j=2..T-1} | p_{j+1} - 2 p_j + p_{j-1} | / dt^2   (pose 0, the ego's, left out),
// over the calls whose plan has at least 4 poses; median and p90 as in PlanChange. Plans that a
// tracker can follow stay within a few m/s^2 (IDM); a plan whose speed jumps between two poses
// shows the jump here (the DiT's token boundaries, diffusion/plan_smoothing.h).
struct PlanAcceleration {
  int calls = 0;
  double median_mps2 = 0.0;
  double p90_mps2 = 0.0;
};

PlanAcceleration MeasurePlanAcceleration(const SimulationLog& log);

}  // namespace g2dp
