// Hand-made scenarios for the scenario tests (see test_scenes_util.h).
#include "tests/scenarios/test_scenes_util.h"

#include <gtest/gtest.h>

#include <cmath>

namespace g2dp {
namespace testing_util {
namespace {

Polygon Rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

Lane StraightLane(int id, Vec2 a, Vec2 b, bool boundaries) {
  Lane lane;
  lane.id = id;
  lane.centerline = Polyline({a, 0.5 * (a + b), b});
  const Vec2 left = 1.75 * Vec2(-(b - a).normalized().y(), (b - a).normalized().x());
  if (boundaries) {
    lane.left_boundary = {a + left, b + left};
    lane.right_boundary = {a - left, b - left};
  }
  lane.speed_limit = 13.4112;
  return lane;
}

Map MakeMap(int num_frames) {
  Map map;
  Lane l1 = StraightLane(1, {0, -1.75}, {60, -1.75}, true);
  Lane l2 = StraightLane(2, {0, -5.25}, {60, -5.25}, true);
  l1.right_neighbor = 2;
  l2.left_neighbor = 1;
  l1.successors = {3};
  l2.successors = {6};
  l1.roadblock_id = l2.roadblock_id = 10;
  Lane l3;  // left turn: quarter circle around (60, 10), radius 11.75, no explicit boundaries
  l3.id = 3;
  std::vector<Vec2> arc;
  for (int i = 0; i <= 8; ++i) {
    const double a = -kPi / 2 + i * kPi / 16;
    arc.emplace_back(60 + 11.75 * std::cos(a), 10 + 11.75 * std::sin(a));
  }
  l3.centerline = Polyline(arc);
  l3.predecessors = {1};
  l3.successors = {4};
  l3.is_connector = true;
  l3.roadblock_id = 11;
  l3.intersection_id = 1;
  l3.speed_limit = 8.0;
  Lane l6 = StraightLane(6, {60, -5.25}, {80, -5.25}, true);
  l6.predecessors = {2};
  l6.successors = {5};
  l6.is_connector = true;
  l6.roadblock_id = 11;
  l6.intersection_id = 1;
  Lane l4 = StraightLane(4, {71.75, 10}, {71.75, 50}, true);
  l4.predecessors = {3};
  l4.roadblock_id = 12;
  l4.width = 3.25;
  Lane l5 = StraightLane(5, {80, -5.25}, {120, -5.25}, true);
  l5.predecessors = {6};
  l5.roadblock_id = 13;
  l5.speed_limit = 0.0;  // unknown
  map.lanes = {l1, l2, l3, l6, l4, l5};
  map.crosswalks = {{21, Rect(55, -7, 59, 0)}};
  map.intersections = {{1, Rect(60, -10, 80, 10)}};
  map.walkways = {{31, Rect(0, -10, 60, -7)}};
  map.pickup_zones = {{41, Rect(20, -7, 40, -3.5)}};
  map.drivable_area = {Rect(0, -7, 60, 0), Rect(60, -10, 80, 10), Rect(70, 10, 73.5, 50),
                       Rect(80, -7, 120, -3.5)};
  TrafficLight light;
  light.id = 7;
  light.lane_ids = {3};
  light.stop_line_center = {60, -1.75};
  light.stop_line_heading = 0.0;
  for (int k = 0; k < num_frames; ++k) {
    light.states.push_back(k < 40   ? TrafficLightState::kGreen
                           : k < 45 ? TrafficLightState::kYellow
                                    : TrafficLightState::kRed);
  }
  light.states[0] = TrafficLightState::kUnknown;
  map.traffic_lights = {light};
  map.BuildIndex();
  return map;
}

// An agent moving from `start` with constant velocity `v`, valid from frame `first_valid`.
Agent MovingAgent(const Scenario& s, int id, AgentType type, Vec2 start, Vec2 v, double length,
                  double width, int first_valid) {
  Agent agent;
  agent.id = id;
  agent.type = type;
  agent.length = length;
  agent.width = width;
  for (int k = 0; k < s.num_frames; ++k) {
    const double t = s.TimeOf(k);
    AgentState st;
    st.x = start.x() + v.x() * t;
    st.y = start.y() + v.y() * t;
    st.heading = std::atan2(v.y(), v.x());
    st.vx = v.x();
    st.vy = v.y();
    st.valid = k >= first_valid;
    agent.states.push_back(st);
  }
  return agent;
}

}  // namespace

Scenario MakeRichScenario() {
  Scenario s;
  s.id = "rich_scene_001";
  s.type = "starting_left_turn";
  s.tags = {"imperfect_expert", "hand_made"};
  s.seed = 0xDEADBEEFCAFEF00DULL;
  s.dt = 0.1;
  s.history_frames = 30;
  s.num_frames = 61;
  s.map = MakeMap(s.num_frames);
  s.agents.push_back(MovingAgent(s, 101, AgentType::kVehicle, {15, -5.25}, {6, 0}, 4.8, 1.9, 0));
  s.agents.push_back(
      MovingAgent(s, 102, AgentType::kPedestrian, {30, -8.5}, {1.2, 0.1}, 0.6, 0.6, 0));
  s.agents.push_back(MovingAgent(s, 103, AgentType::kBicycle, {-5, -5.8}, {4, 0}, 1.8, 0.7, 35));
  s.agents.push_back(
      MovingAgent(s, 104, AgentType::kStaticObject, {50, -8.8}, {0, 0}, 1.0, 0.5, 0));
  s.agents[3].states[5].valid = false;  // a gap in the track
  s.ego_vehicle.height = 1.8;
  for (int k = 0; k < s.num_frames; ++k) {
    EgoState e;
    e.time = s.TimeOf(k);
    e.pose = Pose2{10 + 5 * e.time, -1.75, 0.01 * std::sin(e.time)};
    e.vx = 5.0;
    e.vy = 0.01;
    e.ax = 0.1 * std::cos(e.time);
    e.ay = -0.02;
    e.yaw_rate = 0.01 * std::cos(e.time);
    e.yaw_acceleration = -0.01 * std::sin(e.time);
    e.steering_angle = 0.003 * k;
    e.steering_rate = 0.03;
    s.expert_log.push_back(e);
  }
  s.ego_initial = s.expert_log[s.start_frame()];
  s.route.lane_ids = {1, 3, 4};
  s.route.goal = Pose2{71.75, 45, kPi / 2};
  s.route.goal_region = Rect(70, 40, 73.5, 50);
  return s;
}

void ExpectScenariosEqual(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.type, b.type);
  EXPECT_EQ(a.tags, b.tags);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.dt, b.dt);
  EXPECT_EQ(a.history_frames, b.history_frames);
  EXPECT_EQ(a.num_frames, b.num_frames);
  ASSERT_EQ(a.map.lanes.size(), b.map.lanes.size());
  for (size_t i = 0; i < a.map.lanes.size(); ++i) {
    const Lane& x = a.map.lanes[i];
    const Lane& y = b.map.lanes[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.centerline.points(), y.centerline.points());
    EXPECT_EQ(x.left_boundary, y.left_boundary);
    EXPECT_EQ(x.right_boundary, y.right_boundary);
    EXPECT_EQ(x.width, y.width);
    EXPECT_EQ(x.speed_limit, y.speed_limit);
    EXPECT_EQ(x.predecessors, y.predecessors);
    EXPECT_EQ(x.successors, y.successors);
    EXPECT_EQ(x.left_neighbor, y.left_neighbor);
    EXPECT_EQ(x.right_neighbor, y.right_neighbor);
    EXPECT_EQ(x.is_connector, y.is_connector);
    EXPECT_EQ(x.roadblock_id, y.roadblock_id);
    EXPECT_EQ(x.intersection_id, y.intersection_id);
  }
  auto same_areas = [](const auto& p, const auto& q) {
    ASSERT_EQ(p.size(), q.size());
    for (size_t i = 0; i < p.size(); ++i) {
      EXPECT_EQ(p[i].id, q[i].id);
      EXPECT_EQ(p[i].polygon, q[i].polygon);
    }
  };
  same_areas(a.map.crosswalks, b.map.crosswalks);
  same_areas(a.map.intersections, b.map.intersections);
  same_areas(a.map.walkways, b.map.walkways);
  same_areas(a.map.pickup_zones, b.map.pickup_zones);
  EXPECT_EQ(a.map.drivable_area, b.map.drivable_area);
  ASSERT_EQ(a.map.traffic_lights.size(), b.map.traffic_lights.size());
  for (size_t i = 0; i < a.map.traffic_lights.size(); ++i) {
    const TrafficLight& x = a.map.traffic_lights[i];
    const TrafficLight& y = b.map.traffic_lights[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.lane_ids, y.lane_ids);
    EXPECT_EQ(x.stop_line_center, y.stop_line_center);
    EXPECT_EQ(x.stop_line_heading, y.stop_line_heading);
    EXPECT_EQ(x.states, y.states);
  }
  ASSERT_EQ(a.agents.size(), b.agents.size());
  for (size_t i = 0; i < a.agents.size(); ++i) {
    const Agent& x = a.agents[i];
    const Agent& y = b.agents[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.type, y.type);
    EXPECT_EQ(x.length, y.length);
    EXPECT_EQ(x.width, y.width);
    ASSERT_EQ(x.states.size(), y.states.size());
    for (size_t k = 0; k < x.states.size(); ++k) {
      const AgentState& p = x.states[k];
      const AgentState& q = y.states[k];
      EXPECT_TRUE(p.x == q.x && p.y == q.y && p.heading == q.heading && p.vx == q.vx &&
                  p.vy == q.vy && p.valid == q.valid)
          << "agent " << x.id << " frame " << k;
    }
  }
  const VehicleParameters& v = a.ego_vehicle;
  const VehicleParameters& w = b.ego_vehicle;
  EXPECT_TRUE(v.width == w.width && v.front_length == w.front_length &&
              v.rear_length == w.rear_length && v.wheel_base == w.wheel_base &&
              v.cog_position_from_rear_axle == w.cog_position_from_rear_axle &&
              v.height == w.height && v.max_steering_angle == w.max_steering_angle);
  auto same_ego = [](const EgoState& p, const EgoState& q) {
    return p.time == q.time && p.pose.x == q.pose.x && p.pose.y == q.pose.y &&
           p.pose.heading == q.pose.heading && p.vx == q.vx && p.vy == q.vy && p.ax == q.ax &&
           p.ay == q.ay && p.yaw_rate == q.yaw_rate && p.yaw_acceleration == q.yaw_acceleration &&
           p.steering_angle == q.steering_angle && p.steering_rate == q.steering_rate;
  };
  EXPECT_TRUE(same_ego(a.ego_initial, b.ego_initial));
  ASSERT_EQ(a.expert_log.size(), b.expert_log.size());
  for (size_t k = 0; k < a.expert_log.size(); ++k) {
    EXPECT_TRUE(same_ego(a.expert_log[k], b.expert_log[k])) << "expert log frame " << k;
  }
  EXPECT_EQ(a.route.lane_ids, b.route.lane_ids);
  EXPECT_EQ(a.route.goal.x, b.route.goal.x);
  EXPECT_EQ(a.route.goal.y, b.route.goal.y);
  EXPECT_EQ(a.route.goal.heading, b.route.goal.heading);
  EXPECT_EQ(a.route.goal_region, b.route.goal_region);
}

}  // namespace testing_util
}  // namespace g2dp
