// Reactive IDM agents: the IDM law, which agents exist, following, red lights and removal.
#include "evaluation/idm_agents.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/evaluation/test_scenes.h"

namespace g2dp {
namespace {

TEST(IdmTest, AccelerationFormula) {
  const IdmOptions o;
  // Free road far ahead: a (1 - (v/v0)^4) minus a tiny interaction term.
  EXPECT_NEAR(IdmAcceleration(o, 5.0, 10.0, 1e9, 0.0), 1.0 - std::pow(0.5, 4), 1e-9);
  // s* = 1 + 5 * 1.5 + 5 * 5 / (2 sqrt 2); s = 20.
  const double s_star = 1.0 + 7.5 + 25.0 / (2.0 * std::sqrt(2.0));
  EXPECT_NEAR(IdmAcceleration(o, 5.0, 10.0, 20.0, 0.0),
              1.0 - std::pow(0.5, 4) - std::pow(s_star / 20.0, 2), 1e-12);
  // The gap is floored at s0.
  EXPECT_EQ(IdmAcceleration(o, 5.0, 10.0, 0.2, 5.0), IdmAcceleration(o, 5.0, 10.0, 1.0, 5.0));
}

Agent LoggedAgent(int id, AgentType type, double x, double y, double speed, int frames) {
  Agent a;
  a.id = id;
  a.type = type;
  for (int f = 0; f < frames; ++f) {
    AgentState s;
    s.x = x + speed * 0.1 * (f - 20);
    s.y = y;
    s.vx = speed;
    s.valid = true;
    a.states.push_back(s);
  }
  return a;
}

TEST(IdmAgentsTest, OnlyStartVehiclesOnLanesBecomeAgents) {
  Scenario s = testing::StraightScenario(5.0, 30.0, 5.0, 60);
  s.agents.push_back(LoggedAgent(8, AgentType::kBicycle, 60, 3.5, 4, s.num_frames));
  s.agents.push_back(LoggedAgent(9, AgentType::kVehicle, 60, 30.0, 4, s.num_frames));  // off road
  Agent late = LoggedAgent(10, AgentType::kVehicle, 80, 3.5, 4, s.num_frames);
  for (int f = 0; f <= s.start_frame(); ++f) late.states[f].valid = false;
  s.agents.push_back(late);
  const MapIndex index(s.map);
  IdmAgents agents(s, index, IdmOptions{}, s.ego_initial);
  std::vector<TrackedObject> objects;
  agents.AppendObjects(&objects);
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_EQ(objects[0].id, 7);
}

TEST(IdmAgentsTest, AgentFollowsStoppedEgoWithoutCollision) {
  // Agent 25 m behind a standing ego in the same lane, at 8 m/s.
  Scenario s = testing::StraightScenario(0.0, -1.0, 0.0, 160);
  s.agents.push_back(LoggedAgent(3, AgentType::kVehicle, -25.0, 0.0, 8.0, s.num_frames));
  const MapIndex index(s.map);
  IdmAgents agents(s, index, IdmOptions{}, s.ego_initial);
  const OrientedBox ego_box = s.ego_vehicle.BoxAt(s.ego_initial.pose);
  double min_gap = 1e9;
  std::vector<TrackedObject> objects;
  for (int i = 0; i < 150; ++i) {
    agents.Propagate(s.ego_initial, s.start_frame() + i + 1, 0.1);
    objects.clear();
    agents.AppendObjects(&objects);
    ASSERT_EQ(objects.size(), 1u);
    min_gap = std::min(min_gap, BoxDistance(objects[0].box, ego_box));
  }
  EXPECT_GT(min_gap, 0.5);
  EXPECT_LT(objects[0].speed(), 0.1);  // settled behind the ego
}

TEST(IdmAgentsTest, StopsAtRedLight) {
  Scenario s = testing::StraightScenario(0.0, -1.0, 0.0, 160);
  // Ego far away in lane 2; lane 1 continues into lane 3 (red) at x = 400.
  s.ego_initial.pose = {150.0, 3.5, 0.0};
  s.map.lanes[0].successors = {3};
  Lane next = testing::StraightLane(3, 400.0, 600.0, 0.0, 5, 15.0);
  next.predecessors = {1};
  s.map.lanes.push_back(next);
  s.map.BuildIndex();
  TrafficLight light;
  light.id = 1;
  light.lane_ids = {3};
  light.states.assign(s.num_frames, TrafficLightState::kRed);
  s.map.traffic_lights.push_back(light);
  s.agents.push_back(LoggedAgent(3, AgentType::kVehicle, 370.0, 0.0, 8.0, s.num_frames));
  const MapIndex index(s.map);
  IdmOptions options;
  options.radius = 1000.0;
  IdmAgents agents(s, index, options, s.ego_initial);
  std::vector<TrackedObject> objects;
  for (int i = 0; i < 150; ++i) agents.Propagate(s.ego_initial, s.start_frame() + i + 1, 0.1);
  agents.AppendObjects(&objects);
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_LT(objects[0].box.center.x() + 2.25, 400.0);  // front before the stop line
  EXPECT_GT(objects[0].box.center.x(), 390.0);
  EXPECT_LT(objects[0].speed(), 0.1);
}

TEST(IdmAgentsTest, RemovedBeyondRadius) {
  Scenario s = testing::StraightScenario(0.0, 95.0, 5.0, 60);
  const MapIndex index(s.map);
  IdmAgents agents(s, index, IdmOptions{}, s.ego_initial);
  EXPECT_EQ(agents.size(), 1);
  for (int i = 0; i < 20; ++i) agents.Propagate(s.ego_initial, s.start_frame() + i + 1, 0.1);
  EXPECT_EQ(agents.size(), 0);
}

}  // namespace
}  // namespace g2dp
