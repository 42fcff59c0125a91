// Scene assembly helpers (see scene_builder.h).
#include "scenarios/scene_builder.h"

#include <algorithm>
#include <cmath>

namespace g2dp {

SceneBuilder::SceneBuilder(Sampler& rng, const SceneOptions& options, bool imperfect_expert)
    : rng_(rng), options_(options) {
  style_ = ExpertStyle::Sample(rng_, imperfect_expert);
}

std::shared_ptr<const LanePath> SceneBuilder::Path(const std::vector<int>& lanes) const {
  return std::make_shared<const LanePath>(layout_->map, lanes);
}

double SceneBuilder::SpeedLimit(int lo_kmh, int hi_kmh) {
  const int steps = (hi_kmh - lo_kmh) / 10;
  return (lo_kmh + 10 * rng_.Int(0, steps)) / 3.6;
}

Actor SceneBuilder::Vehicle(const std::shared_ptr<const LanePath>& path, double s, double v,
                            bool long_vehicle) {
  Actor a;
  a.id = NextId();
  a.type = AgentType::kVehicle;
  if (long_vehicle) {
    a.length = rng_.Uniform(9.0, 16.5);
    a.width = rng_.Uniform(2.4, 2.6);
  } else {
    a.length = rng_.Uniform(4.2, 5.3);
    a.width = rng_.Uniform(1.75, 2.05);
  }
  a.front = a.rear = 0.5 * a.length;
  a.path = path;
  a.s = s;
  a.v = v;
  const double limit = layout_->speed_limit;
  IdmParams& p = a.idm;
  p.desired_speed = limit * rng_.Uniform(0.85, 1.08) * (long_vehicle ? 0.85 : 1.0);
  p.time_headway = rng_.Uniform(options_.headway_min, options_.headway_max);
  p.min_gap = rng_.Uniform(1.5, 3.0);
  p.max_accel = long_vehicle ? rng_.Uniform(0.6, 1.0) : rng_.Uniform(1.0, 2.0);
  p.comfort_decel = rng_.Uniform(1.8, 3.0);
  p.curve_lat_accel = rng_.Uniform(2.0, 3.2);
  p.politeness = rng_.Uniform(0.1, 0.5);
  p.lane_change_time = rng_.Uniform(3.5, 6.0);
  p.lateral_bias = std::clamp(rng_.Normal(0.0, 0.1), -0.25, 0.25);
  p.lane_changes = !long_vehicle || rng_.Bernoulli(0.3);
  if (rng_.Bernoulli(options_.imperfect_agent_share + 0.15 * options_.difficulty)) {
    // Imperfect the way logged drivers are: close following, late and hard braking, speeding.
    a.imperfect = true;
    p.time_headway = rng_.Uniform(0.6, 0.9);
    p.comfort_decel = rng_.Uniform(3.5, 4.5);
    p.desired_speed *= rng_.Uniform(1.05, 1.15);
    p.lane_change_threshold = 0.15;
    p.safe_decel = 3.0;
    p.lateral_bias = std::clamp(rng_.Normal(0.0, 0.25), -0.45, 0.45);
  }
  a.lateral.Reset(p.lateral_bias);
  return a;
}

Actor SceneBuilder::Cyclist(const std::shared_ptr<const LanePath>& path, double s, double v) {
  Actor a;
  a.id = NextId();
  a.type = AgentType::kBicycle;
  a.length = rng_.Uniform(1.7, 1.9);
  a.width = rng_.Uniform(0.6, 0.8);
  a.front = a.rear = 0.5 * a.length;
  a.path = path;
  a.s = s;
  a.v = v;
  a.idm.desired_speed = rng_.Uniform(3.5, 6.5);
  a.idm.max_accel = 0.8;
  a.idm.comfort_decel = 2.0;
  a.idm.time_headway = 1.0;
  a.idm.min_gap = 1.5;
  a.idm.lane_changes = false;
  a.idm.lateral_bias = -(0.5 * layout_->lane_width - 0.75);
  a.lateral.Reset(a.idm.lateral_bias);
  return a;
}

Actor SceneBuilder::Parked(const Pose2& pose, double length, double width, AgentType type) {
  Actor a;
  a.id = NextId();
  a.type = type;
  a.length = length;
  a.width = width;
  a.front = a.rear = 0.5 * length;
  a.stationary = true;
  a.v = 0.0;
  // A two-point path through the pose so that Pose() is the given pose.
  Map map;
  Lane lane;
  lane.id = 1;
  const Vec2 dir(std::cos(pose.heading), std::sin(pose.heading));
  lane.centerline = Polyline({pose.position() - dir, pose.position() + dir});
  map.lanes.push_back(lane);
  map.BuildIndex();
  a.path = std::make_shared<const LanePath>(map, std::vector<int>{1});
  a.s = 1.0;
  return a;
}

bool SceneBuilder::Place(Actor actor, double clearance) {
  if (!actor.path || actor.path->empty()) return false;
  const OrientedBox box = actor.Box();
  for (const OrientedBox& other : placed_) {
    if (SignedDistance(box, other) < clearance) return false;
  }
  placed_.push_back(box);
  vehicles_.push_back(std::move(actor));
  return true;
}

int SceneBuilder::FillLane(const std::shared_ptr<const LanePath>& path, double s0, double s1,
                           double speed, double per_100m, double long_share) {
  if (!path || per_100m <= 0.0) return 0;
  int placed = 0;
  const double mean_gap = 100.0 / (per_100m * options_.density_scale);
  double s = s0 + rng_.Uniform(0.0, mean_gap);
  while (s < std::min(s1, path->length() - 10.0)) {
    const bool long_vehicle = rng_.Bernoulli(long_share);
    const double v = std::max(0.0, speed * rng_.Uniform(0.85, 1.0));
    Actor a = Vehicle(path, s, v, long_vehicle);
    const double need = a.length + a.idm.min_gap + 0.8 * v * a.idm.time_headway;
    if (Place(a, 1.0)) ++placed;
    s += std::max(need, mean_gap * rng_.Uniform(0.6, 1.4));
  }
  return placed;
}

void SceneBuilder::RemoveApproaching(const Vec2& point, double radius) {
  std::vector<Actor> keep;
  placed_.clear();
  placed_.push_back(ego_.Box());
  for (Actor& a : vehicles_) {
    const Pose2 pose = a.Pose();
    const Vec2 rel = point - pose.position();
    const bool towards = rel.dot(Vec2(std::cos(pose.heading), std::sin(pose.heading))) > 0.0;
    if (!a.stationary && towards && rel.norm() < radius) continue;
    placed_.push_back(a.Box());
    keep.push_back(std::move(a));
  }
  vehicles_ = std::move(keep);
}

void SceneBuilder::AddWalkers(int count) {
  const Map& map = layout_->map;
  if (map.walkways.empty()) return;
  for (int i = 0; i < count; ++i) {
    const Polygon& poly =
        map.walkways[rng_.Int(0, static_cast<int>(map.walkways.size()) - 1)].polygon;
    // Walk along the middle of the strip: midpoints of matching vertices of its two long sides.
    const size_t n = poly.size();
    std::vector<Vec2> middle;
    for (size_t k = 0; k < n / 2; ++k) middle.push_back(0.5 * (poly[k] + poly[n - 1 - k]));
    const Polyline axis(middle);
    const double len = axis.length();
    if (len < 10.0) continue;
    const double u0 = rng_.Uniform(0.05, 0.9) * len;
    const double walk = rng_.Uniform(15.0, 30.0);
    const bool forward = rng_.Bernoulli(0.5);
    const double u1 = std::clamp(u0 + (forward ? walk : -walk), 0.5, len - 0.5);
    Polyline piece = axis.Slice(std::min(u0, u1), std::max(u0, u1));
    std::vector<Vec2> pts = piece.points();
    if (!forward) std::reverse(pts.begin(), pts.end());
    Pedestrian p;
    p.id = NextId();
    p.path = Polyline(pts);
    if (p.path.empty()) continue;
    p.speed = rng_.Uniform(0.9, 1.6);
    p.started = true;
    p.start_time = -2.0;
    pedestrians_.push_back(p);
  }
}

Pedestrian SceneBuilder::Crosser(const Crossing& crossing, bool reversed, double earliest_start) {
  Pedestrian p;
  p.id = NextId();
  const Vec2 a = reversed ? crossing.to : crossing.from;
  const Vec2 b = reversed ? crossing.from : crossing.to;
  const Vec2 dir = (b - a).normalized();
  p.path = Polyline({a, b, b + 0.6 * dir});
  p.speed = rng_.Uniform(1.0, 1.6);
  p.crossing = true;
  p.earliest_start = earliest_start;
  p.length = rng_.Uniform(0.5, 0.7);
  p.width = rng_.Uniform(0.55, 0.75);
  return p;
}

void SceneBuilder::SetEgo(const std::shared_ptr<const LanePath>& path, double s, double v) {
  ExpertDriver driver(style_, plan_);
  ego_ = driver.MakeEgo(0, layout_->speed_limit);
  ego_.path = path;
  ego_.s = s;
  ego_.v = v;
  placed_.push_back(ego_.Box());
  has_ego_ = true;
}

}  // namespace g2dp
