// Baseline planners (see baseline_planners.h).
#include "evaluation/baseline_planners.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace g2dp {
namespace {

int Steps(const BaselinePlannerOptions& o) {
  return std::max(1, static_cast<int>(std::floor(o.horizon / o.dt + 1e-9)));
}

}  // namespace

bool BaselinePlannerOptions::IsValid(std::string* error) const {
  if (!(dt > 0.0) || !(horizon >= dt)) {
    if (error) *error = "need dt > 0 and horizon >= dt";
    return false;
  }
  return true;
}

bool IdmPlannerOptions::IsValid(std::string* error) const {
  if (!trajectory.IsValid(error) || !idm.IsValid(error)) return false;
  if (!(decel_max > 0.0) || !(lookahead > 0.0) || lateral_margin < 0.0) {
    if (error) *error = "decel_max and lookahead must be positive, lateral_margin >= 0";
    return false;
  }
  return true;
}

Trajectory LogReplayPlanner::Plan(const PlannerInput& input, PlannerReport* /*report*/) {
  const Scenario* scenario = input.scenario;
  if (!scenario || !scenario->has_expert_log()) {
    throw std::runtime_error("log_replay needs the scenario's expert log");
  }
  Trajectory plan;
  plan.dt = scenario->dt;
  plan.start_time = input.time;
  const int last = static_cast<int>(scenario->expert_log.size()) - 1;
  const int steps = static_cast<int>(std::floor(options_.horizon / scenario->dt + 1e-9));
  for (int f = input.frame; f <= std::min(last, input.frame + steps); ++f) {
    plan.poses.push_back(scenario->expert_log[f].pose);
  }
  if (plan.poses.size() < 2) {  // at the log's end: hold the last pose
    plan.poses.push_back(plan.poses.empty() ? input.ego.pose : plan.poses.back());
    if (plan.poses.size() < 2) plan.poses.push_back(plan.poses.back());
  }
  return plan;
}

Trajectory ConstantVelocityPlanner::Plan(const PlannerInput& input, PlannerReport* /*report*/) {
  Trajectory plan;
  plan.dt = options_.dt;
  plan.start_time = input.time;
  const double v = input.ego.vx;
  for (int k = 0; k <= Steps(options_); ++k) {
    plan.poses.push_back(AdvanceAlongHeading(input.ego.pose, v * k * options_.dt));
  }
  return plan;
}

void IdmPlanner::Reset(const Scenario& /*scenario*/) {
  path_lanes_.clear();
  path_ = Polyline();
  lane_starts_.clear();
}

void IdmPlanner::BuildPath(const PlannerInput& input) {
  const Map& map = *input.map;
  const Vec2 p = input.ego.pose.position();
  // Start on the route lane nearest to the ego (heading-aware), else the nearest map lane.
  const std::vector<int>& route = input.route ? input.route->lane_ids : std::vector<int>{};
  int start = -1;
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < route.size(); ++i) {
    const Lane* lane = map.FindLane(route[i]);
    if (!lane || lane->centerline.empty()) continue;
    const PolylineProjection proj = lane->centerline.Project(p);
    const double cost = std::abs(proj.lateral_offset) +
                        2.0 * std::abs(WrapAngle(proj.heading - input.ego.pose.heading));
    if (cost < best) {
      best = cost;
      start = static_cast<int>(i);
    }
  }
  path_lanes_.clear();
  if (start >= 0 && best < 6.0) {
    path_lanes_.assign(route.begin() + start, route.end());
  } else {
    const int nearest = map.NearestLane(p, input.ego.pose.heading, 10.0);
    if (nearest >= 0) path_lanes_.push_back(nearest);
  }
  // Extend beyond the route end through least-curvature successors.
  auto total_length = [&]() {
    double sum = 0.0;
    for (int id : path_lanes_) sum += map.FindLane(id)->centerline.length();
    return sum;
  };
  while (!path_lanes_.empty() && total_length() < options_.lookahead + 60.0) {
    const Lane* last = map.FindLane(path_lanes_.back());
    int next = -1;
    double curvature = std::numeric_limits<double>::infinity();
    for (int id : last->successors) {
      const Lane* s = map.FindLane(id);
      if (!s || s->centerline.empty()) continue;
      const double c = std::abs(s->centerline.CurvatureAt(0.0));
      if (c < curvature) {
        curvature = c;
        next = id;
      }
    }
    if (next < 0 || path_lanes_.size() > 200) break;
    path_lanes_.push_back(next);
  }
  std::vector<Vec2> points;
  lane_starts_.clear();
  double s = 0.0;
  for (int id : path_lanes_) {
    const Lane* lane = map.FindLane(id);
    lane_starts_.emplace_back(s, id);
    const std::vector<Vec2>& pts = lane->centerline.points();
    size_t k = 0;
    if (!points.empty() && (pts.front() - points.back()).norm() < 1e-6) k = 1;
    for (; k < pts.size(); ++k) {
      if (!points.empty()) s += (pts[k] - points.back()).norm();
      points.push_back(pts[k]);
    }
  }
  path_ = Polyline(std::move(points));
}

Trajectory IdmPlanner::Plan(const PlannerInput& input, PlannerReport* report) {
  Trajectory plan;
  plan.dt = options_.trajectory.dt;
  plan.start_time = input.time;
  const int steps = Steps(options_.trajectory);
  if (input.map) BuildPath(input);
  if (path_.empty()) {  // no lane: brake in place along the heading
    ConstantVelocityPlanner fallback(options_.trajectory);
    if (report) report->summary = "no lane: constant velocity";
    return fallback.Plan(input, report);
  }
  const VehicleParameters vehicle = input.vehicle ? *input.vehicle : VehicleParameters{};
  const PolylineProjection ego_proj = path_.Project(input.ego.pose.position());
  const double s_ego = ego_proj.arc_length;
  // Leads: agents whose centre lies on the centreline corridor ahead, and red-lane stop lines.
  std::vector<Lead> leads;
  for (const ObservedAgent& agent : input.agents) {
    const AgentState& a = agent.current();
    if (!a.valid) continue;
    const PolylineProjection proj = path_.Project(a.position());
    if (proj.arc_length <= s_ego) continue;
    if (std::abs(proj.lateral_offset) >
        0.5 * (vehicle.width + agent.width) + options_.lateral_margin) {
      continue;
    }
    const double speed = std::hypot(a.vx, a.vy) * std::cos(WrapAngle(a.heading - proj.heading));
    leads.push_back({proj.arc_length - 0.5 * agent.length, std::max(0.0, speed)});
  }
  for (const auto& [s_lane, id] : lane_starts_) {
    if (s_lane < s_ego + vehicle.front_length - 0.5) continue;  // already past its stop line
    if (input.LightState(id) == TrafficLightState::kRed) leads.push_back({s_lane, 0.0});
  }
  double target = options_.idm.target_velocity;
  for (const auto& [s_lane, id] : lane_starts_) {
    if (s_lane <= s_ego) {
      const double limit = input.map->FindLane(id)->speed_limit;
      target = limit > 0.0 ? limit : options_.idm.target_velocity;
    }
  }
  double s = s_ego;
  double v = std::max(0.0, input.ego.vx);
  plan.poses.push_back(input.ego.pose);
  for (int k = 1; k <= steps; ++k) {
    const double t = (k - 1) * plan.dt;
    double gap = std::numeric_limits<double>::infinity();
    double lead_speed = 0.0;
    for (const Lead& lead : leads) {
      const double g = lead.s + lead.speed * t - (s + vehicle.front_length);
      if (g < gap) {
        gap = g;
        lead_speed = lead.speed;
      }
    }
    const double remaining = path_.length() - s;
    if (remaining < gap) {
      gap = remaining;
      lead_speed = 0.0;
    }
    const double accel = IdmAcceleration(options_.idm, v, target, gap, lead_speed);
    s += plan.dt * v;
    v = std::max(0.0, v + plan.dt * std::clamp(accel, -options_.decel_max, options_.idm.accel_max));
    plan.poses.push_back(path_.PoseAt(s));
  }
  if (report) report->summary = "target " + std::to_string(target) + " m/s";
  return plan;
}

}  // namespace g2dp
