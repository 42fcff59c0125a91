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

}  // namespace g2dp
