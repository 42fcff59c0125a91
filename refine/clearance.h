// Clearance to predicted agents for the trajectory NLP: boxes covered by discs, agents predicted
// at constant velocity, and the disc-pair rows that become hard constraints.
//
// A box of length L and width W is covered by n discs of radius r = sqrt((L / 2n)^2 + (W / 2)^2)
// centred at offsets o_i = -L/2 + (2i + 1) L / (2n) along its heading (the cover contains the box).
// A clearance row for the ego disc at offset o (from the rear axle, along the heading) at pose k
// and an agent disc centred at q with required distance R = r_e + r_a + margin is
//   h(x_k, y_k, theta_k) = |p_k + o (cos theta_k, sin theta_k) - q|^2 - R^2 >= 0.
#pragma once

#include <vector>

#include "core/agent.h"
#include "core/geometry.h"
#include "core/planner.h"
#include "core/trajectory.h"

namespace g2dp {

struct DiscCover {
  std::vector<double> offsets;  // along the heading, from the box centre
  double radius = 0.0;
};

// n = clamp(ceil(L / W), 1, max_discs) discs covering the box (see the header comment).
DiscCover CoverBox(double length, double width, int max_discs);

// An agent's boxes at the NLP's pose times t_k = k dt, in a given frame.
struct PredictedObstacle {
  int agent_id = -1;
  double length = 0.0;
  double width = 0.0;
  std::vector<OrientedBox> boxes;  // one per pose
};

// Constant-velocity predictions (guidance/energy_context.h ConstantVelocityFutures: position
// + v t, heading fixed) of the input's agents whose current centre lies within `max_range` of the
// ego, expressed in `frame`, `num_poses` boxes each.
std::vector<PredictedObstacle> PredictConstantVelocity(const PlannerInput& input,
                                                       const Pose2& frame, int num_poses, double dt,
                                                       double max_range);

struct ClearanceRow {
  int pose = 0;
  double ego_offset = 0.0;              // o: disc centre from the rear axle along the heading
  Vec2 obstacle_center = Vec2::Zero();  // q
  double min_distance = 0.0;            // R
};

struct ClearanceOptions {
  int ego_discs = 3;
  int agent_discs = 3;      // at most
  double margin = 0.2;      // m added to the disc radii
  double activation = 5.0;  // m: rows only where the reference box distance is below this
};

// Rows for every pose k >= 1 and obstacle whose SAT distance to the ego box at reference pose k is
// below `activation`: the ego-disc x agent-disc pairs whose gap |c_e - c_a| - R at the reference is
// below `activation` too (the closest pair always is: the discs cover the boxes). A pair farther
// than that cannot bind unless the solution leaves the reference by more, which the box test
// already assumes; dropping them halves the rows behind a lead car (its far discs, the ego's rear).
std::vector<ClearanceRow> BuildClearanceRows(const Trajectory& reference,
                                             const VehicleParameters& vehicle,
                                             const std::vector<PredictedObstacle>& obstacles,
                                             const ClearanceOptions& options);

// h of one row at a pose, and dh/d(x, y, theta) into grad[0..2] when grad != nullptr.
double ClearanceValue(const ClearanceRow& row, const Pose2& pose, double* grad);

// Smallest SAT signed distance between the ego box along `trajectory` (poses k >= 1) and the
// obstacles' boxes at the same pose index; +infinity without obstacles.
double MinClearance(const Trajectory& trajectory, const VehicleParameters& vehicle,
                    const std::vector<PredictedObstacle>& obstacles);

}  // namespace g2dp
