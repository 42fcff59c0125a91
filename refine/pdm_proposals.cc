// Paths, leaders and IDM profiles for the pdm refiner's proposals (see pdm_proposals.h).
#include "refine/pdm_proposals.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace g2dp {
namespace {

constexpr double kNoLeaderGap = 1e3;  // m, the free-road gap

double EgoSpeed(const PlannerInput& input) { return std::max(0.0, input.ego.vx); }

}  // namespace

Polyline RouteCenterline(const PlannerInput& input, double behind, double ahead) {
  if (!input.map || !input.route) return Polyline();
  std::vector<Vec2> points;
  for (int id : input.route->lane_ids) {
    const Lane* lane = input.map->FindLane(id);
    if (!lane) continue;
    for (const Vec2& p : lane->centerline.points()) {
      if (points.empty() || (points.back() - p).norm() > 1e-6) points.push_back(p);
    }
  }
  Polyline full(std::move(points));
  if (full.empty()) return full;
  const double s = full.Project(input.ego.pose.position()).arc_length;
  return full.Slice(std::max(0.0, s - behind), std::min(full.length(), s + ahead));
}

Polyline OffsetPath(const Polyline& path, double offset) {
  if (offset == 0.0 || path.empty()) return path;
  const std::vector<Vec2>& p = path.points();
  const size_t n = p.size();
  std::vector<Vec2> out(n);
  for (size_t i = 0; i < n; ++i) {
    const Vec2 a = p[i > 0 ? i - 1 : 0], b = p[i + 1 < n ? i + 1 : n - 1];
    const Vec2 t = (b - a).normalized();
    out[i] = p[i] + offset * Vec2(-t.y(), t.x());
  }
  return Polyline(std::move(out));
}

Polyline SamplePath(const Trajectory& sample, double extension) {
  std::vector<Vec2> points;
  for (const Pose2& pose : sample.poses) {
    if (points.empty() || (points.back() - pose.position()).norm() > 0.05) {
      points.push_back(pose.position());
    }
  }
  const Pose2& last = sample.poses.back();
  double heading = last.heading;
  if (points.size() >= 2) {
    const Vec2 d = points.back() - points[points.size() - 2];
    heading = std::atan2(d.y(), d.x());
  }
  if (points.empty()) points.push_back(last.position());
  points.push_back(points.back() + extension * Vec2(std::cos(heading), std::sin(heading)));
  return Polyline(std::move(points));
}

std::vector<std::vector<TrackedObject>> PredictObjects(const PlannerInput& input, int steps,
                                                       double dt, double range) {
  std::vector<std::vector<TrackedObject>> out(steps + 1);
  for (const ObservedAgent& agent : input.agents) {
    if (agent.history.empty() || !agent.current().valid) continue;
    const AgentState& s = agent.current();
    if ((s.position() - input.ego.pose.position()).norm() > range) continue;
    TrackedObject object;
    object.id = agent.id;
    object.type = agent.type;
    object.velocity = Vec2(s.vx, s.vy);
    for (int k = 0; k <= steps; ++k) {
      object.box = OrientedBox{s.position() + object.velocity * (k * dt), s.heading, agent.length,
                               agent.width};
      out[k].push_back(object);
    }
  }
  return out;
}

ProposalPath MakeProposalPath(std::string name, Polyline path,
                              const std::vector<std::vector<TrackedObject>>& objects,
                              const PlannerInput& input, const VehicleParameters& vehicle) {
  ProposalPath out;
  out.name = std::move(name);
  out.path = std::move(path);
  out.leaders.resize(objects.size());
  if (out.path.empty()) return out;
  // Red stop lines on the route's lanes are static leaders.
  std::vector<ProposalPath::Leader> stop_lines;
  if (input.map && input.route) {
    for (const TrafficLight& light : input.map->traffic_lights) {
      bool red = false;
      for (int lane : light.lane_ids) {
        const bool on_route = std::find(input.route->lane_ids.begin(), input.route->lane_ids.end(),
                                        lane) != input.route->lane_ids.end();
        red = red || (on_route && input.LightState(lane) == TrafficLightState::kRed);
      }
      if (!red) continue;
      const PolylineProjection p = out.path.Project(light.stop_line_center);
      if (std::abs(p.lateral_offset) < 3.0) stop_lines.push_back({p.arc_length, 0.0, 0.0});
    }
  }
  for (size_t k = 0; k < objects.size(); ++k) {
    out.leaders[k] = stop_lines;
    for (const TrackedObject& object : objects[k]) {
      const PolylineProjection p = out.path.Project(object.box.center);
      const double corridor = 0.5 * (vehicle.width + object.box.width) + 0.3;
      if (std::abs(p.lateral_offset) >= corridor) continue;
      const double along = object.velocity.dot(Vec2(std::cos(p.heading), std::sin(p.heading)));
      out.leaders[k].push_back({p.arc_length, 0.5 * object.box.length, along});
    }
  }
  return out;
}

Trajectory IdmProposal(const ProposalPath& path, const PlannerInput& input,
                       const VehicleParameters& vehicle, const IdmOptions& idm, double target_speed,
                       int steps, double dt) {
  Trajectory out;
  out.dt = dt;
  out.start_time = input.ego.time;
  double s = path.path.Project(input.ego.pose.position()).arc_length;
  double v = EgoSpeed(input);
  out.poses.reserve(steps + 1);
  out.poses.push_back(input.ego.pose);
  const int last_leaders = static_cast<int>(path.leaders.size()) - 1;
  for (int k = 0; k < steps; ++k) {
    double gap = kNoLeaderGap, v_lead = target_speed;
    for (const ProposalPath::Leader& leader : path.leaders[std::min(k, last_leaders)]) {
      const double g = leader.s - leader.half_length - vehicle.front_length - s;
      if (leader.s > s && g < gap) {
        gap = g;
        v_lead = leader.speed;
      }
    }
    const double accel =
        std::clamp(IdmAcceleration(idm, v, std::max(target_speed, 0.1), std::max(gap, 0.0), v_lead),
                   -idm.decel_max, idm.accel_max);
    v = std::max(0.0, v + dt * accel);
    s += dt * v;
    out.poses.push_back(path.path.PoseAt(s));
  }
  return out;
}

Trajectory BrakingProposal(const Polyline& path, const PlannerInput& input, double decel, int steps,
                           double dt) {
  Trajectory out;
  out.dt = dt;
  out.start_time = input.ego.time;
  double s = path.Project(input.ego.pose.position()).arc_length;
  double v = EgoSpeed(input);
  out.poses.push_back(input.ego.pose);
  for (int k = 0; k < steps; ++k) {
    v = std::max(0.0, v - dt * decel);
    s += dt * v;
    out.poses.push_back(path.PoseAt(s));
  }
  return out;
}

}  // namespace g2dp
