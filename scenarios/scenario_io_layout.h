// Internal to the scenario format: the fixed column orders and letter codes of format version 1
// (docs/scenario_format.md), shared by the reader and the writer.
#pragma once

#include <array>

#include "core/agent.h"
#include "core/map.h"

namespace g2dp {
namespace scenario_io_internal {

// Columns of one ego state row (expert log) and the field names of `ego_initial`.
inline constexpr std::array<const char*, 12> kEgoColumns = {"time",
                                                            "x",
                                                            "y",
                                                            "heading",
                                                            "vx",
                                                            "vy",
                                                            "ax",
                                                            "ay",
                                                            "yaw_rate",
                                                            "yaw_acceleration",
                                                            "steering_angle",
                                                            "steering_rate"};

inline std::array<double, 12> EgoStateRow(const EgoState& s) {
  return {s.time, s.pose.x,   s.pose.y,           s.pose.heading,   s.vx,           s.vy, s.ax,
          s.ay,   s.yaw_rate, s.yaw_acceleration, s.steering_angle, s.steering_rate};
}

inline EgoState EgoStateFromRow(const std::array<double, 12>& r) {
  EgoState s;
  s.time = r[0];
  s.pose = Pose2{r[1], r[2], r[3]};
  s.vx = r[4];
  s.vy = r[5];
  s.ax = r[6];
  s.ay = r[7];
  s.yaw_rate = r[8];
  s.yaw_acceleration = r[9];
  s.steering_angle = r[10];
  s.steering_rate = r[11];
  return s;
}

// Traffic-light states as one letter per frame: U unknown, G green, Y yellow, R red.
inline constexpr char kLightLetters[] = "UGYR";

inline char LightLetter(TrafficLightState state) { return kLightLetters[static_cast<int>(state)]; }

// -1 when `letter` is not one of kLightLetters.
inline int LightFromLetter(char letter) {
  for (int i = 0; i < 4; ++i) {
    if (kLightLetters[i] == letter) return i;
  }
  return -1;
}

}  // namespace scenario_io_internal
}  // namespace g2dp
