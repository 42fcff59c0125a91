// Temporal smoothing of a sampled plan (a Whittaker smoother over the poses, pose 0 fixed).
//
// The DiT decodes the future in tokens of `poses_per_token` poses, each by one linear read-out,
// so the speed of a sample jumps at every token boundary (poses 5 | 6, 10 | 11, ...): on `tune`
// the second difference of the positions there is ~15x its size inside a token, on the recorded
// `tafbw` scenes ~29x (docs/recorded_data.md, "The DiT's token boundaries"). For each column c of
// (x, y, cos, sin), with p the sampled rows and q_0 = p_0 (the ego's current pose),
//   q = argmin  sum_{k=1..T} (q_k - p_k)^2 + lambda sum_{k=1..T-1} (q_{k+1} - 2 q_k + q_{k-1})^2,
// i.e. (I + lambda D'^T D') q_{1..T} = p_{1..T} - lambda D'^T d_0 q_0, with D = [d_0 | D'] the
// second-difference operator over q_0..q_T; (cos, sin) are normalised afterwards. A plan with
// constant velocity has no second differences and is returned unchanged. As a filter on a long
// plan it passes a frequency w (rad per pose) with gain 1 / (1 + lambda (2 - 2 cos w)^2): at
// lambda 10 the 5-pose token period keeps 5 %, a 3 s manoeuvre 98 %. lambda <= 0 leaves the plan
// as it is.
#pragma once

#include "core/trajectory.h"

namespace g2dp {

void SmoothPlanPoses(EgoCentricStates* states, double lambda);

}  // namespace g2dp
