// Disc covers, constant-velocity agent predictions and clearance rows (see clearance.h).
#include "refine/clearance.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "guidance/energy_context.h"

namespace g2dp {

DiscCover CoverBox(double length, double width, int max_discs) {
  DiscCover cover;
  const int n = std::clamp(static_cast<int>(std::ceil(length / std::max(width, 1e-3))), 1,
                           std::max(1, max_discs));
  const double half_step = length / (2.0 * n);
  cover.radius = std::hypot(half_step, width / 2.0);
  for (int i = 0; i < n; ++i) cover.offsets.push_back(-length / 2.0 + (2 * i + 1) * half_step);
  return cover;
}

std::vector<PredictedObstacle> PredictConstantVelocity(const PlannerInput& input,
                                                       const Pose2& frame, int num_poses, double dt,
                                                       double max_range) {
  std::vector<ObservedAgent> near;
  const Vec2 ego = input.ego.pose.position();
  for (const ObservedAgent& agent : input.agents) {
    if (agent.history.empty() || !agent.current().valid) continue;
    if ((agent.current().position() - ego).norm() <= max_range) near.push_back(agent);
  }
  std::vector<PredictedObstacle> out;
  if (num_poses < 1) return out;
  for (NeighbourFuture& future : ConstantVelocityFutures(near, frame, num_poses - 1, dt)) {
    PredictedObstacle obstacle;
    obstacle.agent_id = future.id;
    obstacle.length = future.boxes.front().length;
    obstacle.width = future.boxes.front().width;
    obstacle.boxes = std::move(future.boxes);
    out.push_back(std::move(obstacle));
  }
  return out;
}

std::vector<ClearanceRow> BuildClearanceRows(const Trajectory& reference,
                                             const VehicleParameters& vehicle,
                                             const std::vector<PredictedObstacle>& obstacles,
                                             const ClearanceOptions& options) {
  std::vector<ClearanceRow> rows;
  const DiscCover ego = CoverBox(vehicle.length(), vehicle.width, options.ego_discs);
  for (const PredictedObstacle& obstacle : obstacles) {
    const DiscCover agent = CoverBox(obstacle.length, obstacle.width, options.agent_discs);
    const int n = std::min<int>(reference.size(), obstacle.boxes.size());
    for (int k = 1; k < n; ++k) {
      const OrientedBox& box = obstacle.boxes[k];
      const Pose2& pose = reference.poses[k];
      if (SignedDistance(vehicle.BoxAt(pose), box) >= options.activation) continue;
      for (double ego_offset : ego.offsets) {
        for (double agent_offset : agent.offsets) {
          ClearanceRow row;
          row.pose = k;
          row.ego_offset = vehicle.rear_axle_to_center() + ego_offset;
          row.obstacle_center = box.center + agent_offset * box.Forward();
          row.min_distance = ego.radius + agent.radius + options.margin;
          const double gap =
              std::sqrt(ClearanceValue(row, pose, nullptr) + row.min_distance * row.min_distance) -
              row.min_distance;
          if (gap < options.activation) rows.push_back(row);
        }
      }
    }
  }
  return rows;
}

double ClearanceValue(const ClearanceRow& row, const Pose2& pose, double* grad) {
  const double c = std::cos(pose.heading);
  const double s = std::sin(pose.heading);
  const double dx = pose.x + row.ego_offset * c - row.obstacle_center.x();
  const double dy = pose.y + row.ego_offset * s - row.obstacle_center.y();
  if (grad) {
    grad[0] = 2.0 * dx;
    grad[1] = 2.0 * dy;
    grad[2] = 2.0 * row.ego_offset * (-dx * s + dy * c);
  }
  return dx * dx + dy * dy - row.min_distance * row.min_distance;
}

double MinClearance(const Trajectory& trajectory, const VehicleParameters& vehicle,
                    const std::vector<PredictedObstacle>& obstacles) {
  double best = std::numeric_limits<double>::infinity();
  for (const PredictedObstacle& obstacle : obstacles) {
    const int n = std::min<int>(trajectory.size(), obstacle.boxes.size());
    for (int k = 1; k < n; ++k) {
      best = std::min(best, SignedDistance(vehicle.BoxAt(trajectory.poses[k]), obstacle.boxes[k]));
    }
  }
  return best;
}

}  // namespace g2dp
