// The expert ego driver that produces each scenario's expert log. It has privileged knowledge:
// the plans of everyone else (their paths, lateral manoeuvres and speeds), from which it predicts
// their positions up to `privileged_horizon` seconds ahead (pedestrians 4 s) and treats those as
// leads too. It follows its route, keeps an IDM gap with its own headway, yields to pedestrians,
// stops for red lights, slows for curves (lateral-acceleration, yaw-rate and steering-rate caps,
// so that the closed-loop LQR tracker can follow its log), changes lanes
// when its plan or a lane drop asks for it and the gap is safe, and nudges around parked vehicles
// when the oncoming lane is clear for long enough.
//
// Comfort: the IDM command a* is passed through a jerk limit,
//   a_k = clip(a*, a_{k-1} - J dt, a_{k-1} + J dt),  then clip to [-max_decel, max_accel],
// with a larger J only when a* < -2.5 m/s^2 (an urgent stop), and near standstill a_k >= -(1.5 v +
// 0.1) so that the speed decays smoothly to zero.
#pragma once

#include <string>

#include "scenarios/sampling.h"
#include "scenarios/traffic_idm.h"

namespace g2dp {

// How one expert drives: sampled per scenario ("human-like variation").
struct ExpertStyle {
  double speed_factor = 0.95;       // desired speed / speed limit
  double time_headway = 1.5;        // s
  double min_gap = 2.5;             // m
  double max_accel = 1.4;           // m/s^2
  double comfort_decel = 2.0;       // m/s^2
  double max_decel = 3.8;           // m/s^2
  double jerk_limit = 2.4;          // m/s^3
  double urgent_jerk = 3.0;         // m/s^3
  double curve_lat_accel = 2.2;     // m/s^2
  double max_yaw_rate = 0.65;       // rad/s
  double max_steering_rate = 0.35;  // rad/s, caps the speed where the path's curvature changes
  double lateral_bias = 0.0;        // m, left positive
  double lane_change_time = 5.0;    // s
  double privileged_horizon = 2.0;  // s
  double nudge_clearance = 0.6;     // m between the ego and a parked vehicle it passes
  bool imperfect = false;

  template <typename V>
  void Visit(V& v) {
    v("speed_factor", speed_factor, "desired speed as a fraction of the speed limit");
    v("time_headway", time_headway, "IDM time headway (s)");
    v("min_gap", min_gap, "IDM standstill gap (m)");
    v("max_accel", max_accel, "IDM maximum acceleration (m/s^2)");
    v("comfort_decel", comfort_decel, "IDM comfortable deceleration (m/s^2)");
    v("max_decel", max_decel, "hard deceleration limit (m/s^2)");
    v("jerk_limit", jerk_limit, "jerk limit (m/s^3)");
    v("urgent_jerk", urgent_jerk, "jerk limit when stopping urgently (m/s^3)");
    v("curve_lat_accel", curve_lat_accel, "lateral acceleration taken in curves (m/s^2)");
    v("max_yaw_rate", max_yaw_rate, "yaw-rate cap in curves (rad/s)");
    v("max_steering_rate", max_steering_rate,
      "steering-rate cap where curvature changes, L v |dk/ds| / (1 + (L k)^2) (rad/s)");
    v("lateral_bias", lateral_bias, "offset from the lane centre (m)");
    v("lane_change_time", lane_change_time, "duration of a lane change (s)");
    v("privileged_horizon", privileged_horizon, "how far ahead others' plans are used (s)");
    v("nudge_clearance", nudge_clearance, "clearance when nudging around parked vehicles (m)");
    v("imperfect", imperfect, "an imperfect demonstration (close following, late braking)");
  }
  bool IsValid(std::string* error) const;

  // A careful driver drawn from the population, or an imperfect one (close following, late and
  // hard braking, speeding, no anticipation).
  static ExpertStyle Sample(Sampler& rng, bool imperfect);
};

// What the scenario asks of the expert.
struct ExpertPlan {
  double lane_change_time = -1.0;  // s; < 0 none
  int lane_change_direction = 0;   // +1 left, -1 right
  double speed_override = -1.0;    // m/s desired speed instead of speed_factor x limit
  bool nudge = true;
};

class ExpertDriver {
 public:
  ExpertDriver(ExpertStyle style, ExpertPlan plan) : style_(style), plan_(plan) {}

  // The ego Actor with this style's IDM parameters and the Pacifica's extents.
  Actor MakeEgo(int id, double speed_limit) const;
  // The acceleration command for the ego at time t (the TrafficSim ego controller).
  double Step(TrafficSim& sim, Actor& ego, int frame, double t);

  const ExpertStyle& style() const { return style_; }
  double lane_change_started() const { return lane_change_started_; }
  int nudged_actor() const { return nudged_actor_; }

 private:
  void MaybeChangeLane(TrafficSim& sim, Actor& ego, double t);
  // Plans a nudge around a parked vehicle ahead; returns the index of a parked vehicle it must
  // wait behind (-1 none).
  int MaybeNudge(TrafficSim& sim, Actor& ego);

  ExpertStyle style_;
  ExpertPlan plan_;
  double prev_accel_ = 0.0;
  double lane_change_started_ = -1.0;
  double last_lane_change_try_ = -1e9;
  int nudged_actor_ = -1;
};

}  // namespace g2dp
