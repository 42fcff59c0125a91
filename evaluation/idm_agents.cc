// IDM agents (see idm_agents.h).
#include "evaluation/idm_agents.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace g2dp {
namespace {

TrackedObject ObjectOf(const g2dp::Agent& agent, int frame) {
  const AgentState& s = agent.states[frame];
  TrackedObject o;
  o.id = agent.id;
  o.type = agent.type;
  o.box = agent.BoxAt(frame);
  o.velocity = Vec2(s.vx, s.vy);
  return o;
}

bool IsOpenLoop(AgentType type) {
  return type == AgentType::kPedestrian || type == AgentType::kStaticObject;
}

Shape ShapeOf(const OrientedBox& box) {
  Shape s;
  s.Add(box);
  return s;
}

// Start lane: lanes containing the centre, else (inside an intersection) the connectors there;
// the one whose heading at the nearest point is closest to the agent's. -1 when none.
int StartingLane(const MapIndex& map, const Vec2& center, double heading) {
  std::vector<int> candidates;
  for (size_t i = 0; i < map.lanes().size(); ++i) {
    if (!map.lane(i).is_connector && map.LaneContains(static_cast<int>(i), center)) {
      candidates.push_back(static_cast<int>(i));
    }
  }
  if (candidates.empty() && map.InIntersection(center)) {
    for (size_t i = 0; i < map.lanes().size(); ++i) {
      if (map.lane(i).is_connector && map.LaneContains(static_cast<int>(i), center)) {
        candidates.push_back(static_cast<int>(i));
      }
    }
  }
  int best = -1;
  double best_diff = std::numeric_limits<double>::infinity();
  for (int c : candidates) {
    const PolylineProjection p = map.lane(c).lane->centerline.Project(center);
    const double diff = std::abs(WrapAngle(p.heading - heading));
    if (diff < best_diff) {
      best_diff = diff;
      best = c;
    }
  }
  return best;
}

}  // namespace

bool IdmOptions::IsValid(std::string* error) const {
  if (!(target_velocity > 0) || !(min_gap > 0) || headway_time < 0 || !(accel_max > 0) ||
      !(decel_max > 0) || !(radius > 0) || minimum_path_length < 0) {
    if (error) *error = "IDM parameters must be positive (headway, path length non-negative)";
    return false;
  }
  return true;
}

double IdmAcceleration(const IdmOptions& o, double v, double v_target, double gap, double v_lead) {
  const double s_star = o.min_gap + v * o.headway_time +
                        v * (v - v_lead) / (2.0 * std::sqrt(o.accel_max * o.decel_max));
  const double s = std::max(gap, o.min_gap);
  return o.accel_max * (1.0 - std::pow(v / v_target, o.exponent) - (s_star / s) * (s_star / s));
}

void AppendOpenLoopObjects(const Scenario& scenario, int frame, std::vector<TrackedObject>* out) {
  for (const g2dp::Agent& agent : scenario.agents) {
    if (IsOpenLoop(agent.type) && agent.ValidAt(frame)) out->push_back(ObjectOf(agent, frame));
  }
}

void AppendLogObjects(const Scenario& scenario, int frame, std::vector<TrackedObject>* out) {
  for (const g2dp::Agent& agent : scenario.agents) {
    if (agent.ValidAt(frame)) out->push_back(ObjectOf(agent, frame));
  }
}

IdmAgents::IdmAgents(const Scenario& scenario, const MapIndex& map, const IdmOptions& options,
                     const EgoState& ego)
    : scenario_(&scenario), map_(&map), options_(options) {
  const int frame = scenario.start_frame();
  std::vector<Shape> occupied;
  occupied.push_back(ShapeOf(scenario.ego_vehicle.BoxAt(ego.pose)));
  std::vector<TrackedObject> open_loop;
  AppendOpenLoopObjects(scenario, frame, &open_loop);
  for (const TrackedObject& o : open_loop) occupied.push_back(ShapeOf(o.box));
  for (const g2dp::Agent& source : scenario.agents) {
    if (source.type != AgentType::kVehicle || !source.ValidAt(frame)) continue;
    const AgentState& s = source.states[frame];
    const int lane = StartingLane(map, s.position(), s.heading);
    if (lane < 0) continue;
    Agent agent;
    agent.id = source.id;
    agent.length = source.length;
    agent.width = source.width;
    agent.route = {lane};
    agent.path = map.lane(lane).lane->centerline;
    agent.progress = agent.path.Project(s.position()).arc_length;
    const Shape box = ShapeOf(BoxOf(agent));
    bool blocked = false;
    for (const Shape& other : occupied) blocked = blocked || ShapesIntersect(box, other);
    if (blocked) continue;
    const double speed = std::hypot(s.vx, s.vy);
    agent.velocity = std::isnan(speed) ? ego.speed() : speed;
    const double limit = map.lane(lane).lane->speed_limit;
    agent.target_velocity = limit > 0.0 ? limit : options.target_velocity;
    agent.occupancy = box;
    occupied.push_back(box);
    agents_.push_back(std::move(agent));
  }
}

OrientedBox IdmAgents::BoxOf(const Agent& agent) const {
  const Pose2 pose = agent.path.PoseAt(std::clamp(agent.progress, 0.0, agent.path.length()));
  return OrientedBox{pose.position(), pose.heading, agent.length, agent.width};
}

void IdmAgents::PlanRoute(Agent* agent, int frame) const {
  while (agent->path.length() - agent->progress <
         options_.minimum_path_length + agent->target_velocity * options_.headway_time) {
    const LaneEntry& last = map_->lane(agent->route.back());
    int best = -1;
    double best_curvature = std::numeric_limits<double>::infinity();
    for (int edge : last.outgoing) {
      const TrafficLightState light = map_->map().LightState(map_->lane(edge).id, frame);
      const bool allowed = map_->lane(edge).has_traffic_light ? light == TrafficLightState::kGreen
                                                              : light != TrafficLightState::kRed;
      if (!allowed) continue;
      const double curvature = std::abs(map_->lane(edge).lane->centerline.CurvatureAt(0.0));
      if (curvature < best_curvature) {
        best_curvature = curvature;
        best = edge;
      }
    }
    if (best < 0) break;
    agent->route.push_back(best);
    std::vector<Vec2> points = agent->path.Slice(agent->progress, agent->path.length()).points();
    const std::vector<Vec2>& next = map_->lane(best).lane->centerline.points();
    points.insert(points.end(), next.begin(), next.end());
    agent->path = Polyline(std::move(points));
    agent->progress = 0.0;
  }
}

void IdmAgents::ProjectedFootprint(const Agent& agent, Shape* out) const {
  out->Clear();
  const double s0 = std::clamp(agent.progress - 0.5 * agent.length, 0.0, agent.path.length());
  const double s1 =
      std::clamp(agent.progress + 0.5 * agent.length + agent.velocity * options_.headway_time, 0.0,
                 agent.path.length());
  AddBufferedPolyline(agent.path.Slice(s0, s1).points(), 0.5 * agent.width, out);
  out->Add(BoxOf(agent));
}

void IdmAgents::StopLines(const Agent& agent, int frame, std::vector<Shape>* out) const {
  out->clear();
  for (int lane : agent.route) {
    const LaneEntry& entry = map_->lane(lane);
    if (map_->map().LightState(entry.id, frame) != TrafficLightState::kRed) continue;
    // The stop line: a 1 m deep strip across the lane at the start of the red lane.
    const Pose2 start = entry.lane->centerline.PoseAt(0.0);
    out->push_back(ShapeOf(OrientedBox{start.position(), start.heading, 1.0, entry.lane->width}));
  }
}

void IdmAgents::Propagate(const EgoState& ego, int next_frame, double tspan) {
  const OrientedBox ego_box = scenario_->ego_vehicle.BoxAt(ego.pose);
  agents_.erase(std::remove_if(agents_.begin(), agents_.end(),
                               [&](const Agent& a) {
                                 return (BoxOf(a).center - ego_box.center).norm() > options_.radius;
                               }),
                agents_.end());
  std::vector<TrackedObject> open_loop;
  AppendOpenLoopObjects(*scenario_, next_frame, &open_loop);
  std::vector<Shape> static_shapes;
  for (const TrackedObject& o : open_loop) static_shapes.push_back(ShapeOf(o.box));
  const Shape ego_shape = ShapeOf(ego_box);
  std::vector<Shape> stop_lines;
  Shape path_buffer;
  for (Agent& agent : agents_) {
    PlanRoute(&agent, next_frame);
    StopLines(agent, next_frame, &stop_lines);
    path_buffer.Clear();
    AddBufferedPolyline(agent.path.Slice(agent.progress, agent.path.length()).points(),
                        0.5 * agent.width, &path_buffer);
    // Nearest occupancy entry (other than the agent itself) intersecting the path-to-go.
    double gap = std::numeric_limits<double>::infinity();
    double lead_speed = 0.0;
    auto consider = [&](const Shape& shape, double speed, double heading) {
      if (!ShapesIntersect(path_buffer, shape)) return;
      const double d = ShapeDistance(agent.occupancy, shape);
      if (d < gap) {
        gap = d;
        lead_speed = speed * std::cos(WrapAngle(heading - BoxOf(agent).heading));
      }
    };
    consider(ego_shape, ego.speed(), ego.pose.heading);
    for (const Shape& s : static_shapes) consider(s, 0.0, 0.0);
    for (const Shape& s : stop_lines) consider(s, 0.0, BoxOf(agent).heading);
    for (const Agent& other : agents_) {
      if (&other != &agent) consider(other.occupancy, other.velocity, BoxOf(other).heading);
    }
    double length_rear = 0.0;
    if (gap == std::numeric_limits<double>::infinity()) {
      gap = agent.path.length() - agent.progress;
      lead_speed = 0.0;
      length_rear = 0.5 * agent.length;
    }
    const double limit = map_->lane(agent.route.back()).lane->speed_limit;
    if (limit > 0.0) agent.target_velocity = limit;
    const double accel = IdmAcceleration(options_, agent.velocity, agent.target_velocity,
                                         gap - length_rear, lead_speed);
    agent.progress += tspan * agent.velocity;
    agent.velocity = std::max(
        0.0, agent.velocity + tspan * std::clamp(accel, -options_.decel_max, options_.accel_max));
    ProjectedFootprint(agent, &agent.occupancy);
  }
}

void IdmAgents::AppendObjects(std::vector<TrackedObject>* out) const {
  for (const Agent& agent : agents_) {
    TrackedObject o;
    o.id = agent.id;
    o.type = AgentType::kVehicle;
    o.box = BoxOf(agent);
    o.velocity = agent.velocity * Vec2(std::cos(o.box.heading), std::sin(o.box.heading));
    out->push_back(o);
  }
}

}  // namespace g2dp
