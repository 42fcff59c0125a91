// The joint IDM traffic simulation (see traffic_idm.h).
#include "scenarios/traffic_idm.h"

#include <algorithm>
#include <cmath>

namespace g2dp {
namespace {

constexpr double kCorridorMargin = 0.35;   // m added to the half widths of the corridor test
constexpr double kPedestrianBuffer = 1.0;  // m around a pedestrian in the corridor test
constexpr double kYellowStopDecel = 3.0;   // m/s^2: stop on yellow when this suffices
constexpr double kDeadEndMargin = 30.0;    // m before a dropped lane's end where vehicles stop
constexpr double kInf = std::numeric_limits<double>::infinity();

double Lookahead(const Actor& a) { return std::clamp(a.v * 4.0 + 25.0, 40.0, 160.0); }

}  // namespace

Pose2 Actor::Pose() const {
  const double d = lateral.Offset(s);
  const Vec2 p = path->Position(s, d);
  const double kappa = path->CurvatureAt(s);
  const double heading =
      path->HeadingAt(s) + std::atan(lateral.Slope(s) / std::max(0.2, 1.0 - kappa * d));
  return {p.x(), p.y(), WrapAngle(heading)};
}

OrientedBox Actor::Box() const {
  const Pose2 pose = Pose();
  OrientedBox box;
  box.heading = pose.heading;
  box.length = length;
  box.width = width;
  box.center =
      pose.position() + 0.5 * (front - rear) * Vec2(std::cos(pose.heading), std::sin(pose.heading));
  return box;
}

OrientedBox Pedestrian::Box() const {
  OrientedBox box;
  box.center = Position();
  box.heading = Heading();
  box.length = length;
  box.width = width;
  return box;
}

double IdmAccel(const IdmParams& p, double v, double v0, const std::vector<Obstacle>& obstacles) {
  v0 = std::max(v0, 0.1);
  const double free_term = std::pow(v / v0, 4.0);
  double interaction = 0.0;
  const double sqrt_ab = 2.0 * std::sqrt(p.max_accel * p.comfort_decel);
  for (const Obstacle& o : obstacles) {
    const double s_star =
        p.min_gap + std::max(0.0, v * p.time_headway + v * (v - o.speed) / sqrt_ab);
    const double gap = std::max(o.gap, 0.1);
    interaction = std::max(interaction, (s_star / gap) * (s_star / gap));
  }
  const double a = p.max_accel * (1.0 - free_term - interaction);
  return std::clamp(a, -p.max_decel, p.max_accel);
}

TrafficSim::TrafficSim(const RoadLayout& layout, int num_frames, int history_frames, double dt)
    : layout_(layout), num_frames_(num_frames), history_frames_(history_frames), dt_(dt) {
  for (size_t k = 0; k < layout.forward.size(); ++k) {
    for (size_t j = 0; j < layout.forward[k].size(); ++j) {
      lane_slot_[layout.forward[k][j]] = {1, static_cast<int>(k), static_cast<int>(j)};
    }
    for (size_t j = 0; j < layout.backward[k].size(); ++j) {
      lane_slot_[layout.backward[k][j]] = {-1, static_cast<int>(k), static_cast<int>(j)};
    }
  }
}

int TrafficSim::AddVehicle(Actor actor) {
  vehicles_.push_back(std::move(actor));
  return static_cast<int>(vehicles_.size()) - 1;
}

int TrafficSim::AddPedestrian(Pedestrian pedestrian) {
  pedestrians_.push_back(std::move(pedestrian));
  return static_cast<int>(pedestrians_.size()) - 1;
}

int TrafficSim::SetEgo(Actor ego, EgoController controller) {
  ego.ego = true;
  ego_index_ = AddVehicle(std::move(ego));
  ego_controller_ = std::move(controller);
  return ego_index_;
}

Pose2 TrafficSim::PredictedPose(const Actor& actor, double tau) const {
  const double s =
      actor.s + std::max(0.0, actor.v * tau + 0.5 * std::min(0.0, actor.a) * tau * tau);
  const double d = actor.lateral.Offset(s);
  const Vec2 p = actor.path->Position(s, d);
  return {p.x(), p.y(), actor.path->HeadingAt(s) + std::atan(actor.lateral.Slope(s))};
}

void TrafficSim::ObstaclesFromVehicle(const Actor& self, const Vec2& self_pos, const Vec2& self_dir,
                                      const Actor& other, int index, const Pose2& pose,
                                      const Vec2& center, double lookahead,
                                      std::vector<Obstacle>* out) const {
  const double reach = lookahead + other.length + self.front + 5.0;
  const Vec2 rel = center - self_pos;
  if (rel.squaredNorm() > reach * reach) return;
  // Paths turn by at most a right angle, so anything ahead on them is ahead of this half-plane.
  if (rel.dot(self_dir) < -(0.5 * other.length + 3.0)) return;
  double sp = 0.0, dp = 0.0;
  if (!self.path->Project(center, self.s - 2.0, self.s + lookahead, &sp, &dp)) return;
  if (sp <= self.s || std::abs(dp) > 12.0) return;
  const double dh = WrapAngle(pose.heading - self.path->HeadingAt(sp));
  const double half_lat =
      0.5 * (std::abs(std::sin(dh)) * other.length + std::abs(std::cos(dh)) * other.width);
  const double half_lon =
      0.5 * (std::abs(std::cos(dh)) * other.length + std::abs(std::sin(dh)) * other.width);
  const double d_self = self.lateral.Offset(sp);
  if (std::abs(dp - d_self) >= half_lat + 0.5 * self.width + kCorridorMargin) return;
  const double gap = sp - half_lon - (self.s + self.front);
  out->push_back({gap, std::max(0.0, other.v * std::cos(dh)), index});
}

void TrafficSim::CollectObstacles(const Actor& self, double horizon,
                                  std::vector<Obstacle>* out) const {
  out->clear();
  const double lookahead = Lookahead(self);
  const Vec2 self_pos = self.path->Position(self.s, self.lateral.Offset(self.s));
  const double self_heading = self.path->HeadingAt(self.s);
  const Vec2 self_dir(std::cos(self_heading), std::sin(self_heading));
  for (size_t j = 0; j < vehicles_.size(); ++j) {
    const Actor& other = vehicles_[j];
    if (other.id == self.id || !other.active) continue;
    const bool cached = j < poses_.size();
    const Pose2 pose = cached ? poses_[j] : other.Pose();
    const Vec2 center = cached ? centers_[j] : other.Box().center;
    ObstaclesFromVehicle(self, self_pos, self_dir, other, static_cast<int>(j), pose, center,
                         lookahead, out);
    if (horizon > 0.0 && !other.stationary && other.v > 0.5) {
      for (double tau = 1.0; tau <= horizon + 1e-9; tau += 1.0) {
        const Pose2 p = PredictedPose(other, tau);
        const Vec2 c = p.position() + 0.5 * (other.front - other.rear) *
                                          Vec2(std::cos(p.heading), std::sin(p.heading));
        ObstaclesFromVehicle(self, self_pos, self_dir, other, static_cast<int>(j), p, c, lookahead,
                             out);
      }
    }
  }
  // Pedestrians in (or predicted to walk into) the corridor.
  const double ped_horizon = horizon > 0.0 ? std::max(horizon, 4.0) : 2.5;
  for (const Pedestrian& p : pedestrians_) {
    if ((p.Position() - self_pos).norm() > lookahead + 10.0) continue;
    double best = kInf;
    const double last_tau = p.Walking() ? ped_horizon : 0.0;
    for (double tau = 0.0; tau <= last_tau + 1e-9; tau += 0.5) {
      const Vec2 q = p.path.PointAt(p.progress + p.speed * tau);
      double sp = 0.0, dp = 0.0;
      if (!self.path->Project(q, self.s, self.s + lookahead, &sp, &dp)) continue;
      if (std::abs(dp - self.lateral.Offset(sp)) >=
          0.5 * self.width + kPedestrianBuffer + 0.5 * p.width)
        continue;
      const double gap = sp - 0.5 * p.length - (self.s + self.front);
      if (gap > -self.front) best = std::min(best, gap);
    }
    if (best < kInf) out->push_back({best, 0.0, -1});
  }
  // Stop lines of red and yellow lights on connectors ahead.
  const double front_s = self.s + self.front;
  for (const LaneSpan& span : self.path->spans()) {
    const double gap = span.s_begin - front_s;
    if (gap < -0.5 || gap > lookahead) continue;
    const TrafficLightState state = layout_.map.LightState(span.lane_id, frame_);
    if (state == TrafficLightState::kRed) {
      auto it = self.go_on_yellow.find(span.lane_id);
      if (it == self.go_on_yellow.end() || !it->second || gap > 6.0) out->push_back({gap, 0.0, -1});
    } else if (state == TrafficLightState::kYellow) {
      auto it = self.go_on_yellow.find(span.lane_id);
      if (it == self.go_on_yellow.end()) {
        const double needed = self.v * self.v / (2.0 * std::max(gap, 0.1));
        it = self.go_on_yellow.emplace(span.lane_id, needed > kYellowStopDecel).first;
      }
      if (!it->second) out->push_back({gap, 0.0, -1});
    }
  }
  if (DeadEndAhead(self, lookahead + kDeadEndMargin)) {
    out->push_back({self.path->length() - kDeadEndMargin - front_s, 0.0, -1});
  }
}

bool TrafficSim::DeadEndAhead(const Actor& self, double distance) const {
  const std::vector<LaneSpan>& spans = self.path->spans();
  if (spans.empty()) return false;
  const int last = spans.back().lane_id;
  if (std::find(layout_.dead_end_lanes.begin(), layout_.dead_end_lanes.end(), last) ==
      layout_.dead_end_lanes.end()) {
    return false;
  }
  return self.path->length() - (self.s + self.front) < distance;
}

double TrafficSim::CurveSpeed(const Actor& self, double v0, double max_yaw_rate) const {
  const double b = self.idm.comfort_decel;
  const double preview = self.v * self.v / (2.0 * b) + 20.0;
  for (double ds = 0.0; ds <= preview; ds += 2.0) {
    const double kappa = std::abs(self.path->CurvatureAt(self.s + ds));
    if (kappa < 1e-4) continue;
    double vc = std::sqrt(self.idm.curve_lat_accel / kappa);
    if (max_yaw_rate > 0.0) vc = std::min(vc, max_yaw_rate / kappa);
    v0 = std::min(v0, std::sqrt(vc * vc + 2.0 * b * ds));
  }
  return v0;
}

double TrafficSim::ExpertCurveSpeed(const Actor& self, double v0, const CurveLimits& limits) const {
  const double preview = self.v * self.v / (2.0 * limits.decel) + 20.0;
  const LanePath& path = *self.path;
  for (double ds = 0.0; ds <= preview; ds += 0.5) {
    const double s = self.s + ds;
    const double kappa = std::abs(path.CurvatureAt(s));
    double vc = v0;
    if (kappa > 1e-4) {
      vc = std::min({vc, std::sqrt(limits.lat_accel / kappa), limits.yaw_rate / kappa});
    }
    const double dkappa = std::abs(path.CurvatureAt(s + 1.0) - path.CurvatureAt(s - 1.0)) / 2.0;
    if (limits.steer_rate > 0.0 && dkappa > 1e-5) {
      const double lk = limits.wheel_base * kappa;
      vc = std::min(vc, limits.steer_rate * (1.0 + lk * lk) / (limits.wheel_base * dkappa));
    }
    v0 = std::min(v0, std::sqrt(vc * vc + 2.0 * limits.decel * ds));
  }
  return v0;
}

std::shared_ptr<const LanePath> TrafficSim::NeighborPath(int lane_id, int direction) const {
  const auto key = std::make_pair(lane_id, direction);
  auto cached = neighbor_paths_.find(key);
  if (cached != neighbor_paths_.end()) return cached->second;
  std::shared_ptr<const LanePath> result;
  auto slot = lane_slot_.find(lane_id);
  if (slot != lane_slot_.end()) {
    const auto [dir, section, index] = slot->second;
    const int j = index - direction;
    const auto& lanes = dir > 0 ? layout_.forward : layout_.backward;
    if (j >= 0 && j < static_cast<int>(lanes[section].size())) {
      const std::vector<int> chain =
          dir > 0 ? layout_.ForwardChain(section, j) : layout_.BackwardChain(section, j);
      result = std::make_shared<const LanePath>(layout_.map, chain);
    }
  }
  neighbor_paths_[key] = result;
  return result;
}

double TrafficSim::TryLaneChange(Actor& self, const std::shared_ptr<const LanePath>& target,
                                 double safe_decel, double duration, bool execute) {
  if (!target || target->empty()) return -kInf;
  const Pose2 pose = self.Pose();
  double s_t = 0.0, d_t = 0.0;
  if (!target->Project(pose.position(), 0.0, target->length(), &s_t, &d_t)) return -kInf;
  if (std::abs(d_t) > 6.0 || s_t + self.front + 40.0 > target->length()) return -kInf;
  // Anyone beside or behind in the target lane.
  for (const Actor& other : vehicles_) {
    if (other.id == self.id || !other.active) continue;
    const OrientedBox box = other.Box();
    if ((box.center - pose.position()).norm() > 90.0) continue;
    double so = 0.0, dn = 0.0;
    if (!target->Project(box.center, s_t - 90.0, s_t + 30.0, &so, &dn)) continue;
    if (std::abs(dn) > 0.5 * (other.width + self.width) + 0.6) continue;
    const double half = 0.5 * other.length;
    if (so + half > s_t - self.rear - 1.0 && so - half < s_t + self.front + 1.0) return -kInf;
    if (so < s_t) {
      const double gap_back = (s_t - self.rear) - (so + half);
      if (gap_back < 2.0 + 0.3 * other.v) return -kInf;
      if (other.stationary) continue;
      const double a_f =
          IdmAccel(other.idm, other.v, other.idm.desired_speed, {{gap_back, self.v, -1}});
      if (a_f < -safe_decel) return -kInf;
    }
  }
  // Hypothetically on the target path.
  const std::shared_ptr<const LanePath> old_path = self.path;
  const LateralProfile old_lateral = self.lateral;
  const double old_s = self.s;
  const double length = std::clamp(self.v * duration, 20.0, 120.0);
  self.path = target;
  self.s = s_t;
  self.lateral.Reset(d_t);
  self.lateral.AddRamp(s_t, length, self.idm.lateral_bias - d_t);
  std::vector<Obstacle> obstacles;
  CollectObstacles(self, self.ego ? 2.0 : 0.0, &obstacles);
  bool safe = true;
  for (const Obstacle& o : obstacles) {
    if (o.actor >= 0 && o.gap < 2.0 + 0.5 * std::max(0.0, self.v - o.speed)) safe = false;
  }
  const double a_new =
      IdmAccel(self.idm, self.v, CurveSpeed(self, self.idm.desired_speed, 0.0), obstacles);
  if (!safe || !execute) {
    self.path = old_path;
    self.lateral = old_lateral;
    self.s = old_s;
    return safe ? a_new : -kInf;
  }
  self.last_lane_change = Time(frame_);
  return a_new;
}

void TrafficSim::MaybeChangeLane(Actor& actor, double t) {
  if (actor.type != AgentType::kVehicle || !actor.idm.lane_changes) return;
  if (actor.lateral.Active(actor.s)) return;
  const bool cut_in = t >= actor.cut_in_time && actor.cut_in_direction != 0;
  if (!cut_in && ((frame_ + actor.id * 7) % 10 != 0 || t - actor.last_lane_change < 6.0)) return;
  const int lane = actor.path->LaneAt(actor.s + actor.front);
  if (!lane_slot_.count(lane)) return;
  for (const LaneSpan& span : actor.path->spans()) {
    const Lane* l = layout_.map.FindLane(span.lane_id);
    if (l && l->is_connector && span.s_begin > actor.s && span.s_begin < actor.s + 60.0) return;
  }
  if (cut_in) {
    const double a = TryLaneChange(actor, NeighborPath(lane, actor.cut_in_direction), 3.0,
                                   actor.idm.lane_change_time, true);
    if (a > -kInf) actor.cut_in_direction = 0;
    return;
  }
  const bool forced = DeadEndAhead(actor, 220.0);
  std::vector<Obstacle> obstacles;
  CollectObstacles(actor, 0.0, &obstacles);
  const double a_cur =
      IdmAccel(actor.idm, actor.v, CurveSpeed(actor, actor.idm.desired_speed, 0.0), obstacles);
  for (int direction : {1, -1}) {
    const std::shared_ptr<const LanePath> target = NeighborPath(lane, direction);
    if (!target) continue;
    const double safe = forced ? 3.0 : actor.idm.safe_decel;
    const double a_new = TryLaneChange(actor, target, safe, actor.idm.lane_change_time, false);
    if (a_new == -kInf) continue;
    double incentive = a_new - a_cur + (direction < 0 ? 0.1 : 0.0);
    if (forced) incentive += direction > 0 ? 3.0 : -3.0;
    if (incentive > actor.idm.lane_change_threshold) {
      TryLaneChange(actor, target, safe, actor.idm.lane_change_time, true);
      return;
    }
  }
}

double TrafficSim::AgentAccel(Actor& actor, double t) {
  std::vector<Obstacle> obstacles;
  CollectObstacles(actor, 0.0, &obstacles);
  double v0 = t >= actor.slow_time ? actor.slow_speed : actor.idm.desired_speed;
  v0 = CurveSpeed(actor, v0, 0.0);
  double a = IdmAccel(actor.idm, actor.v, v0, obstacles);
  if (t >= actor.stop_time && t < actor.resume_time) {
    a = std::min(a, -std::min(actor.stop_decel, 1.5 * actor.v + 0.05));
  }
  return a;
}

bool TrafficSim::SafeToCross(const Pedestrian& p) const {
  std::vector<Vec2> points;
  for (double u = p.progress; u <= p.path.length(); u += 1.5) points.push_back(p.path.PointAt(u));
  points.push_back(p.path.PointAt(p.path.length()));
  bool ego_close = false;
  for (const Actor& v : vehicles_) {
    if (!v.active || v.stationary) continue;
    const Vec2 pos = v.path->Position(v.s, v.lateral.Offset(v.s));
    if ((pos - p.Position()).norm() > 200.0) continue;
    double conflict = kInf;
    for (const Vec2& q : points) {
      double sp = 0.0, dp = 0.0;
      if (!v.path->Project(q, v.s - v.rear - 2.0, v.s + 160.0, &sp, &dp)) continue;
      if (std::abs(dp - v.lateral.Offset(sp)) < 0.5 * v.width + 1.2)
        conflict = std::min(conflict, sp);
    }
    if (conflict == kInf || conflict < v.s - v.rear - 0.5) continue;
    const double dist = conflict - (v.s + v.front);
    if (dist < 0.0) return false;
    const double b = v.ego ? p.ego_decel : p.other_decel;
    const double required = v.v < 0.5 ? 1.0 : v.v * v.v / (2.0 * b) + v.v * 1.0 + 2.5;
    if (dist < required) return false;
    if (v.ego && p.trigger_ego_distance > 0.0 && dist <= p.trigger_ego_distance) ego_close = true;
  }
  return p.trigger_ego_distance <= 0.0 || ego_close;
}

void TrafficSim::StepPedestrians(double t) {
  for (Pedestrian& p : pedestrians_) {
    if (!p.started && t >= p.earliest_start && (!p.crossing || SafeToCross(p))) {
      p.started = true;
      p.start_time = t;
    }
    if (p.started) p.progress = std::min(p.path.length(), p.progress + p.speed * dt_);
  }
}

void TrafficSim::Record(int frame) {
  for (Actor& a : vehicles_) {
    AgentState st;
    if (a.active) {
      const Pose2 pose = a.Pose();
      const Vec2 c = a.ego ? pose.position() : a.Box().center;
      st = {c.x(), c.y(), pose.heading, a.v * std::cos(pose.heading), a.v * std::sin(pose.heading),
            true};
    }
    a.log.resize(num_frames_);
    a.log[frame] = st;
    if (a.ego) {
      a.lane_log.resize(num_frames_, -1);
      a.lane_log[frame] = a.path->LaneAt(a.s + 0.5 * (a.front - a.rear));
    }
  }
  for (Pedestrian& p : pedestrians_) {
    const Vec2 c = p.Position();
    const double h = p.Heading();
    const double v = p.Walking() ? p.speed : 0.0;
    p.log.resize(num_frames_);
    p.log[frame] = {c.x(), c.y(), h, v * std::cos(h), v * std::sin(h), true};
  }
}

void TrafficSim::RefreshPoses() {
  poses_.resize(vehicles_.size());
  centers_.resize(vehicles_.size());
  for (size_t i = 0; i < vehicles_.size(); ++i) {
    const Actor& a = vehicles_[i];
    if (!a.active) continue;
    poses_[i] = a.Pose();
    centers_[i] =
        poses_[i].position() +
        0.5 * (a.front - a.rear) * Vec2(std::cos(poses_[i].heading), std::sin(poses_[i].heading));
  }
}

void TrafficSim::Run() {
  std::vector<double> accel(vehicles_.size(), 0.0);
  for (frame_ = 0; frame_ < num_frames_; ++frame_) {
    Record(frame_);
    RefreshPoses();
    if (frame_ == num_frames_ - 1) break;
    const double t = Time(frame_);
    StepPedestrians(t);
    for (size_t i = 0; i < vehicles_.size(); ++i) {
      Actor& a = vehicles_[i];
      accel[i] = 0.0;
      if (!a.active || a.stationary) continue;
      if (a.ego) {
        accel[i] = ego_controller_(*this, a, frame_, t);
      } else {
        MaybeChangeLane(a, t);
        accel[i] = AgentAccel(a, t);
      }
    }
    for (size_t i = 0; i < vehicles_.size(); ++i) {
      Actor& a = vehicles_[i];
      if (!a.active || a.stationary) continue;
      const double v_new = std::max(0.0, a.v + accel[i] * dt_);
      a.s += 0.5 * (a.v + v_new) * dt_;
      a.a = (v_new - a.v) / dt_;
      a.v = v_new;
      a.lateral.Compact(a.s - 50.0);
      if (!a.ego && a.s + a.front > a.path->length()) a.active = false;
    }
  }
}

}  // namespace g2dp
