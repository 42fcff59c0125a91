// The expert ego driver (see expert_driver.h).
#include "scenarios/expert_driver.h"

#include <algorithm>
#include <cmath>

namespace g2dp {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

bool ExpertStyle::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (speed_factor <= 0.0 || speed_factor > 1.5) return fail("speed_factor must be in (0, 1.5]");
  if (time_headway <= 0.0 || min_gap <= 0.0) return fail("time_headway and min_gap must be > 0");
  if (max_accel <= 0.0 || comfort_decel <= 0.0 || max_decel < comfort_decel) {
    return fail("need max_accel > 0 and 0 < comfort_decel <= max_decel");
  }
  if (jerk_limit <= 0.0 || urgent_jerk < jerk_limit)
    return fail("need 0 < jerk_limit <= urgent_jerk");
  if (curve_lat_accel <= 0.0 || max_yaw_rate <= 0.0) return fail("curve limits must be > 0");
  if (max_steering_rate < 0.0) return fail("max_steering_rate must be >= 0 (0: no cap)");
  if (lane_change_time < 2.0) return fail("lane_change_time must be >= 2 s");
  return true;
}

ExpertStyle ExpertStyle::Sample(Sampler& rng, bool imperfect) {
  ExpertStyle s;
  s.speed_factor = rng.Uniform(0.88, 1.02);
  s.time_headway = rng.Uniform(1.1, 2.0);
  s.min_gap = rng.Uniform(2.0, 3.5);
  s.max_accel = rng.Uniform(1.0, 1.5);
  s.comfort_decel = rng.Uniform(1.5, 2.4);
  s.jerk_limit = rng.Uniform(1.2, 2.0);
  s.curve_lat_accel = rng.Uniform(1.8, 2.6);
  s.max_yaw_rate = rng.Uniform(0.55, 0.7);
  s.lateral_bias = std::clamp(rng.Normal(0.0, 0.12), -0.3, 0.3);
  s.lane_change_time = rng.Uniform(4.0, 6.5);
  if (imperfect) {
    s.imperfect = true;
    s.speed_factor = rng.Uniform(1.05, 1.18);
    s.time_headway = rng.Uniform(0.5, 0.8);
    s.min_gap = rng.Uniform(1.0, 1.8);
    s.comfort_decel = rng.Uniform(3.0, 4.0);
    s.max_decel = 6.0;
    s.jerk_limit = rng.Uniform(4.0, 6.0);
    s.urgent_jerk = 10.0;
    s.max_accel = rng.Uniform(1.8, 2.6);
    s.privileged_horizon = 0.0;
    s.lane_change_time = rng.Uniform(2.5, 3.5);
  }
  return s;
}

Actor ExpertDriver::MakeEgo(int id, double speed_limit) const {
  const VehicleParameters vp;
  Actor ego;
  ego.id = id;
  ego.ego = true;
  ego.length = vp.length();
  ego.width = vp.width;
  ego.front = vp.front_length;
  ego.rear = vp.rear_length;
  ego.imperfect = style_.imperfect;
  ego.idm.desired_speed =
      plan_.speed_override > 0.0 ? plan_.speed_override : style_.speed_factor * speed_limit;
  ego.idm.time_headway = style_.time_headway;
  ego.idm.min_gap = style_.min_gap;
  ego.idm.max_accel = style_.max_accel;
  ego.idm.comfort_decel = style_.comfort_decel;
  ego.idm.max_decel = style_.max_decel;
  ego.idm.curve_lat_accel = style_.curve_lat_accel;
  ego.idm.lateral_bias = style_.lateral_bias;
  ego.idm.lane_change_time = style_.lane_change_time;
  ego.idm.lane_changes = false;
  ego.lateral.Reset(style_.lateral_bias);
  return ego;
}

void ExpertDriver::MaybeChangeLane(TrafficSim& sim, Actor& ego, double t) {
  if (ego.lateral.Active(ego.s) || t - last_lane_change_try_ < 0.5) return;
  int direction = 0;
  double safe = 1.5;
  if (plan_.lane_change_direction != 0 && plan_.lane_change_time >= 0.0 &&
      t >= plan_.lane_change_time && lane_change_started_ < 0.0) {
    direction = plan_.lane_change_direction;
  } else if (sim.DeadEndAhead(ego, 250.0)) {
    direction = 1;
    safe = 2.0;
  }
  if (direction == 0) return;
  last_lane_change_try_ = t;
  const int lane = ego.path->LaneAt(ego.s + ego.front);
  for (const LaneSpan& span : ego.path->spans()) {
    const Lane* l = sim.layout().map.FindLane(span.lane_id);
    if (l && l->is_connector && span.s_begin > ego.s && span.s_begin < ego.s + 50.0) return;
  }
  const double a = sim.TryLaneChange(ego, sim.NeighborPath(lane, direction),
                                     style_.imperfect ? 3.0 : safe, style_.lane_change_time, true);
  if (a > -kInf && lane_change_started_ < 0.0 && plan_.lane_change_direction == direction) {
    lane_change_started_ = t;
  }
}

int ExpertDriver::MaybeNudge(TrafficSim& sim, Actor& ego) {
  if (!plan_.nudge || ego.lateral.Active(ego.s)) return -1;
  const double lane_w = sim.layout().lane_width;
  const LanePath& path = *ego.path;
  std::vector<Actor>& vehicles = sim.vehicles();
  for (size_t j = 0; j < vehicles.size(); ++j) {
    const Actor& other = vehicles[j];
    if (!other.stationary || static_cast<int>(j) == nudged_actor_) continue;
    const OrientedBox box = other.Box();
    double sp = 0.0, dp = 0.0;
    if (!path.Project(box.center, ego.s, ego.s + 70.0, &sp, &dp) || sp <= ego.s + ego.front)
      continue;
    const double dh = WrapAngle(box.heading - path.HeadingAt(sp));
    const double half_lat =
        0.5 * (std::abs(std::sin(dh)) * box.length + std::abs(std::cos(dh)) * box.width);
    const double half_lon =
        0.5 * (std::abs(std::cos(dh)) * box.length + std::abs(std::sin(dh)) * box.width);
    const double d_self = ego.lateral.Offset(sp);
    if (std::abs(dp - d_self) >= half_lat + 0.5 * ego.width + 0.35) continue;
    const double clearance = 0.5 * ego.width + style_.nudge_clearance;
    const double d_req = dp < 0.0 ? dp + half_lat + clearance : dp - half_lat - clearance;
    if (std::abs(d_req) > lane_w * 1.2) return static_cast<int>(j);  // blocked: wait behind
    const double length_in = std::clamp(4.0 * ego.v, 12.0, 40.0);
    const double rear_s = sp - half_lon;
    double ramp_start = rear_s - 1.0 - ego.front - length_in;
    double ramp_len = length_in;
    if (ramp_start < ego.s + 0.5) {
      ramp_len = rear_s - 1.0 - ego.front - ego.s - 0.5;
      ramp_start = ego.s + 0.5;
    }
    if (ramp_len < 6.0) return static_cast<int>(j);
    const double ramp_back = sp + half_lon + 1.0 + ego.rear;
    const double length_out = std::clamp(4.0 * ego.v, 12.0, 40.0);
    // Leaving the lane: the oncoming lane must stay clear until the ego is back.
    if (std::abs(d_req) > 0.5 * lane_w - 0.5 * ego.width - 0.15) {
      const double zone_begin = ramp_start;
      const double zone_end = ramp_back + length_out + ego.front;
      // Time to clear the zone when accelerating at 1 m/s^2 from the current speed.
      const double dist = zone_end - ego.s;
      const double t_clear = -ego.v + std::sqrt(ego.v * ego.v + 2.0 * dist);
      for (const Actor& o : vehicles) {
        if (o.ego || !o.active || o.stationary) continue;
        const OrientedBox ob = o.Box();
        double so = 0.0, dn = 0.0;
        if (!path.Project(ob.center, ego.s - 5.0, ego.s + 300.0, &so, &dn)) continue;
        if (std::abs(dn) > 2.5 * lane_w) continue;
        const bool oncoming = std::abs(WrapAngle(ob.heading - path.HeadingAt(so))) > 2.0;
        if (!oncoming) continue;
        if (so + 0.5 * o.length < zone_begin) continue;  // already past
        const double t_arrive = (so - 0.5 * o.length - zone_end) / std::max(o.v, 0.5);
        if (so < zone_end || t_arrive < t_clear + 0.5) return static_cast<int>(j);
      }
    }
    ego.lateral.AddRamp(ramp_start, ramp_len, d_req - d_self);
    ego.lateral.AddRamp(ramp_back, length_out, d_self - d_req);
    nudged_actor_ = static_cast<int>(j);
    return -1;
  }
  return -1;
}

double ExpertDriver::Step(TrafficSim& sim, Actor& ego, int /*frame*/, double t) {
  MaybeChangeLane(sim, ego, t);
  const int wait_behind = MaybeNudge(sim, ego);
  std::vector<Obstacle> obstacles;
  sim.CollectObstacles(ego, style_.privileged_horizon, &obstacles);
  if (wait_behind >= 0) {
    // Wait well behind the parked vehicle so that the nudge can start from there.
    for (Obstacle& o : obstacles) {
      if (o.actor == wait_behind) o.gap -= 8.0;
    }
  }
  TrafficSim::CurveLimits limits;
  limits.lat_accel = style_.curve_lat_accel;
  limits.yaw_rate = style_.max_yaw_rate;
  limits.steer_rate = style_.max_steering_rate;
  limits.decel = 0.5 * style_.comfort_decel;  // the jerk limit delays the braking onset
  const double v0 = sim.ExpertCurveSpeed(ego, ego.idm.desired_speed, limits);
  const double a_cmd = IdmAccel(ego.idm, ego.v, v0, obstacles);
  const double dt = sim.dt();
  const double j_down = a_cmd < -2.5 ? style_.urgent_jerk : style_.jerk_limit;
  double a = std::clamp(a_cmd, prev_accel_ - j_down * dt, prev_accel_ + style_.jerk_limit * dt);
  a = std::clamp(a, -style_.max_decel, style_.max_accel);
  if (ego.v < 1.5 && a < 0.0 && !style_.imperfect) a = std::max(a, -(1.5 * ego.v + 0.1));
  if (ego.v <= 0.01 && a < 0.0) a = 0.0;
  prev_accel_ = a;
  return a;
}

}  // namespace g2dp
