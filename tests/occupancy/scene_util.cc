#include "tests/occupancy/scene_util.h"

#include <cmath>

namespace g2dp::occupancy_test {
namespace {

std::vector<Vec2> Line(double y, double x0, double x1, double step) {
  std::vector<Vec2> points;
  for (double x = x0; x <= x1 + 1e-9; x += step) points.emplace_back(x, y);
  return points;
}

}  // namespace

Map StraightRoad(int num_frames, int red_from) {
  Map map;
  for (int k = 0; k < 2; ++k) {
    Lane lane;
    lane.id = k + 1;
    const double y = k * kLaneWidth;
    lane.centerline = Polyline(Line(y, -120.0, 220.0, 5.0));
    lane.left_boundary = Line(y + 0.5 * kLaneWidth, -120.0, 220.0, 5.0);
    lane.right_boundary = Line(y - 0.5 * kLaneWidth, -120.0, 220.0, 5.0);
    lane.width = kLaneWidth;
    lane.speed_limit = 13.9;
    lane.left_neighbor = k == 0 ? 2 : -1;
    lane.right_neighbor = k == 1 ? 1 : -1;
    lane.roadblock_id = 1;
    map.lanes.push_back(lane);
  }
  map.drivable_area.push_back(
      {Vec2(-120, -1.75), Vec2(220, -1.75), Vec2(220, 5.25), Vec2(-120, 5.25)});
  map.crosswalks.push_back({1, {Vec2(30, -1.75), Vec2(34, -1.75), Vec2(34, 5.25), Vec2(30, 5.25)}});
  TrafficLight light;
  light.id = 1;
  light.lane_ids = {1};
  light.stop_line_center = Vec2(28.0, 0.0);
  light.stop_line_heading = 0.0;
  for (int f = 0; f < num_frames; ++f) {
    light.states.push_back(f >= red_from ? TrafficLightState::kRed : TrafficLightState::kGreen);
  }
  map.traffic_lights.push_back(light);
  map.BuildIndex();
  return map;
}

Scenario StraightRoadScenario(int future_frames, double ego_speed) {
  Scenario s;
  s.id = "straight_road";
  s.type = "test";
  s.dt = 0.1;
  s.history_frames = 20;
  s.num_frames = s.history_frames + 1 + future_frames;
  s.map = StraightRoad(s.num_frames, s.num_frames);
  for (int f = 0; f < s.num_frames; ++f) {
    EgoState e;
    e.time = s.TimeOf(f);
    e.pose = Pose2{ego_speed * s.TimeOf(f), 0.0, 0.0};
    e.vx = ego_speed;
    s.expert_log.push_back(e);
  }
  s.ego_initial = s.expert_log[s.history_frames];
  s.route.lane_ids = {1};
  s.route.goal = Pose2{200.0, 0.0, 0.0};
  return s;
}

Agent ConstantVelocityAgent(const Scenario& scenario, int id, AgentType type, double x0, double y0,
                            double vx, double vy, double heading, double length, double width) {
  Agent agent;
  agent.id = id;
  agent.type = type;
  agent.length = length;
  agent.width = width;
  for (int f = 0; f < scenario.num_frames; ++f) {
    const double t = scenario.TimeOf(f);
    agent.states.push_back(AgentState{x0 + vx * t, y0 + vy * t, heading, vx, vy, true});
  }
  return agent;
}

ObservedAgent Observed(int id, AgentType type, double x, double y, double heading, double vx,
                       double vy, double length, double width, int history, double yaw_rate) {
  ObservedAgent agent;
  agent.id = id;
  agent.type = type;
  agent.length = length;
  agent.width = width;
  for (int k = history - 1; k >= 0; --k) {
    const double t = -0.1 * k;
    agent.history.push_back(
        AgentState{x + vx * t, y + vy * t, heading + yaw_rate * t, vx, vy, true});
  }
  return agent;
}

PlannerInput EgoOnlyInput(const Pose2& ego) {
  PlannerInput input;
  input.ego.pose = ego;
  input.ego_history = {input.ego};
  return input;
}

}  // namespace g2dp::occupancy_test
