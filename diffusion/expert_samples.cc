#include "diffusion/expert_samples.h"

#include <cmath>
#include <stdexcept>

namespace g2dp {

bool AugmentationOptions::IsValid(std::string* error) const {
  if (!(probability >= 0.0 && probability <= 1.0) || max_lateral < 0.0 || max_yaw < 0.0 ||
      max_speed_change < 0.0 || blend_poses < 1) {
    if (error) *error = "need probability in [0, 1], non-negative bounds and blend_poses >= 1";
    return false;
  }
  if (!(dynamics_dropout >= 0.0 && dynamics_dropout <= 1.0)) {
    if (error) *error = "need dynamics_dropout in [0, 1], got " + std::to_string(dynamics_dropout);
    return false;
  }
  return true;
}

std::vector<int> SampleFrames(const Scenario& scenario, int future_poses) {
  std::vector<int> frames;
  if (!scenario.has_expert_log()) return frames;
  const int last = static_cast<int>(scenario.expert_log.size()) - 1 - future_poses;
  for (int f = scenario.start_frame(); f <= last; ++f) frames.push_back(f);
  return frames;
}

void ExpertInputAt(const Scenario& scenario, int frame, int history, PlannerInput* input) {
  if (!scenario.has_expert_log() || frame < 0 ||
      frame >= static_cast<int>(scenario.expert_log.size())) {
    throw std::invalid_argument("ExpertInputAt: scenario '" + scenario.id +
                                "' has no expert state at frame " + std::to_string(frame));
  }
  input->frame = frame;
  input->time = scenario.TimeOf(frame);
  input->ego = scenario.expert_log[frame];
  input->ego_history.clear();
  for (int g = frame - history + 1; g <= frame; ++g) {
    input->ego_history.push_back(scenario.expert_log[std::max(g, 0)]);
  }
  input->agents.clear();
  for (const Agent& agent : scenario.agents) {
    if (!agent.ValidAt(frame)) continue;
    ObservedAgent observed;
    observed.id = agent.id;
    observed.type = agent.type;
    observed.length = agent.length;
    observed.width = agent.width;
    for (int g = frame - history + 1; g <= frame; ++g) {
      observed.history.push_back(g >= 0 ? agent.states[g] : AgentState{});
    }
    input->agents.push_back(std::move(observed));
  }
  input->map = &scenario.map;
  input->route = &scenario.route;
  input->vehicle = &scenario.ego_vehicle;
  input->scenario = nullptr;  // a learned planner sees no privileged information
}

Trajectory ExpertFuture(const Scenario& scenario, int frame, int future_poses) {
  Trajectory out;
  out.dt = scenario.dt;
  out.start_time = scenario.TimeOf(frame);
  const int last = static_cast<int>(scenario.expert_log.size()) - 1;
  for (int k = 0; k <= future_poses; ++k) {
    out.poses.push_back(scenario.expert_log[std::min(frame + k, last)].pose);
  }
  return out;
}

bool PerturbSample(const AugmentationOptions& options, Rng& rng, PlannerInput* input,
                   Trajectory* target) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  if (unit(rng) >= options.probability || input->ego.vx < options.min_speed) return false;
  const double lateral = (2.0 * unit(rng) - 1.0) * options.max_lateral;
  const double yaw = (2.0 * unit(rng) - 1.0) * options.max_yaw;
  const double speed = (2.0 * unit(rng) - 1.0) * options.max_speed_change;
  const Pose2 original = input->ego.pose;
  const Vec2 offset = lateral * Vec2(-std::sin(original.heading), std::cos(original.heading));
  input->ego.pose =
      Pose2{original.x + offset.x(), original.y + offset.y(), WrapAngle(original.heading + yaw)};
  input->ego.vx = std::max(0.0, input->ego.vx + speed);
  if (!input->ego_history.empty()) input->ego_history.back() = input->ego;
  for (int k = 0; k < target->size(); ++k) {
    const double s = std::min(1.0, static_cast<double>(k) / options.blend_poses);
    const double w = 1.0 - s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
    Pose2& p = target->poses[k];
    p.x += w * offset.x();
    p.y += w * offset.y();
    p.heading = WrapAngle(p.heading + w * yaw);
  }
  return true;
}

bool DropsDynamics(const AugmentationOptions& options, Rng& rng) {
  if (options.dynamics_dropout <= 0.0) return false;
  return std::uniform_real_distribution<double>(0.0, 1.0)(rng) < options.dynamics_dropout;
}

}  // namespace g2dp
