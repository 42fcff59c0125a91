// Fixtures for the refine tests (see refine_test_util.h).
#include "tests/refine/refine_test_util.h"

#include <algorithm>
#include <cmath>

namespace g2dp::testing {

Trajectory RolloutSample(const Pose2& start, double speed, double accel, double curvature,
                         int num_poses, double dt) {
  Trajectory t;
  t.dt = dt;
  Pose2 p = start;
  double v = speed;
  t.poses.push_back(p);
  for (int k = 1; k < num_poses; ++k) {
    const double d = dt * (v + 0.5 * dt * accel);
    const double phi = p.heading + 0.5 * curvature * d;
    p.x += d * std::cos(phi);
    p.y += d * std::sin(phi);
    p.heading += curvature * d;
    v += dt * accel;
    t.poses.push_back(p);
  }
  return t;
}

RefineRequest RequestOf(const RefineScene& scene) {
  RefineRequest request;
  request.sample = &scene.sample;
  request.input = &scene.input;
  return request;
}

std::unique_ptr<RefineScene> MakeStraightScene(double speed) {
  auto scene = std::make_unique<RefineScene>();
  scene->input.ego.pose = Pose2{100.0, 50.0, 0.3};
  scene->input.ego.vx = speed;
  scene->input.ego_history = {scene->input.ego};
  scene->input.vehicle = &scene->vehicle;
  scene->sample = RolloutSample(scene->input.ego.pose, speed, 0.0, 0.0, 31, 0.1);
  return scene;
}

void AddStaticObstacle(RefineScene* scene, double ahead, double left) {
  ObservedAgent agent;
  agent.id = static_cast<int>(scene->input.agents.size()) + 1;
  agent.type = AgentType::kStaticObject;
  agent.length = 4.5;
  agent.width = 2.0;
  const Pose2& ego = scene->input.ego.pose;
  const Vec2 center = ToGlobal(ego, Vec2(ahead, left));
  AgentState state;
  state.x = center.x();
  state.y = center.y();
  state.heading = ego.heading;
  state.valid = true;
  agent.history = {state};
  scene->input.agents.push_back(agent);
}

std::vector<PredictedObstacle> EgoFrameObstacles(const RefineScene& scene) {
  return PredictConstantVelocity(scene.input, scene.input.ego.pose, scene.sample.size(),
                                 scene.sample.dt, 100.0);
}

double TestClearanceEnergy::ValueAtWaypoint(int, const Pose2& pose, double* grad) const {
  const double c = std::cos(pose.heading), s = std::sin(pose.heading);
  const Vec2 center(pose.x + offset_ * c, pose.y + offset_ * s);
  double value = 0.0;
  if (grad) std::fill(grad, grad + 3, 0.0);
  for (const Vec2& q : centers_) {
    const Vec2 d = center - q;
    const double dist = std::max(d.norm(), 1e-9);
    const double gap = distance_ - dist;
    if (gap <= 0.0) continue;
    value += gap * gap;
    if (grad) {
      const Vec2 dvalue_dcenter = -2.0 * gap * d / dist;
      grad[0] += dvalue_dcenter.x();
      grad[1] += dvalue_dcenter.y();
      grad[2] += dvalue_dcenter.dot(Vec2(-offset_ * s, offset_ * c));
    }
  }
  return value;
}

double WrongGradientEnergy::ValueAtWaypoint(int, const Pose2& pose, double* grad) const {
  if (grad) {
    grad[0] = 3.0 * pose.x;
    grad[1] = 0.0;
    grad[2] = 0.0;
  }
  return pose.x * pose.x;
}

double MaxAbsAccel(const Trajectory& t) {
  const std::vector<double> a = t.Accelerations();
  double worst = 0.0;
  for (size_t k = 1; k + 1 < a.size(); ++k) worst = std::max(worst, std::abs(a[k]));
  return worst;
}

}  // namespace g2dp::testing
