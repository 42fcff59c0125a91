// Agents (other road users and static objects) and the ego vehicle's state and parameters.
#pragma once

#include <string>
#include <vector>

#include "core/geometry.h"

namespace g2dp {

enum class AgentType { kVehicle, kPedestrian, kBicycle, kStaticObject };
const char* AgentTypeToString(AgentType type);
// Throws std::invalid_argument naming the value when unknown.
AgentType StringToAgentType(const std::string& name);
// Vulnerable road users (pedestrians, bicycles) and objects, as nuPlan's collision groups.
inline bool IsVulnerable(AgentType t) {
  return t == AgentType::kPedestrian || t == AgentType::kBicycle;
}

// One agent state at one frame. Position is the box centre; velocity is in the global frame.
struct AgentState {
  double x = 0.0;
  double y = 0.0;
  double heading = 0.0;
  double vx = 0.0;
  double vy = 0.0;
  bool valid = false;

  Vec2 position() const { return {x, y}; }
  double speed() const;
};

// A recorded or simulated agent: states at every scenario frame (10 Hz), invalid where unseen.
struct Agent {
  int id = -1;
  AgentType type = AgentType::kVehicle;
  double length = 4.5;  // m
  double width = 2.0;   // m
  std::vector<AgentState> states;

  bool ValidAt(int frame) const;
  OrientedBox BoxAt(int frame) const;  // requires ValidAt(frame)
};

// Ego vehicle geometry; nuPlan's Chrysler Pacifica by default (nuplan_metrics.md 1.3).
struct VehicleParameters {
  double width = 2.297;
  double front_length = 4.049;  // rear axle to front bumper
  double rear_length = 1.127;   // rear axle to rear bumper
  double wheel_base = 3.089;
  double cog_position_from_rear_axle = 1.67;
  double height = 1.777;
  double max_steering_angle = kPi / 3.0;

  double length() const { return front_length + rear_length; }
  // Distance from the rear axle forward to the box centre: length/2 - rear_length (1.461 m).
  double rear_axle_to_center() const { return length() / 2.0 - rear_length; }
  OrientedBox BoxAt(const Pose2& rear_axle) const;
};

// Ego state at the rear axle: pose, longitudinal/lateral velocity and acceleration in the body
// frame, yaw rate, and the tire steering angle and its rate.
struct EgoState {
  double time = 0.0;  // s, 0 at the scenario start
  Pose2 pose;
  double vx = 0.0;
  double vy = 0.0;
  double ax = 0.0;
  double ay = 0.0;
  double yaw_rate = 0.0;
  double yaw_acceleration = 0.0;
  double steering_angle = 0.0;
  double steering_rate = 0.0;

  double speed() const;
};

}  // namespace g2dp
