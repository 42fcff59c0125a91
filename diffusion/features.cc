#include "diffusion/features.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace g2dp {
namespace {

constexpr double kPosMean = 10.0, kPosStd = 20.0, kSpeedStd = 10.0, kAccelStd = 2.0;
constexpr double kSizeStd = 5.0;

float NormX(double x) { return static_cast<float>((x - kPosMean) / kPosStd); }
float NormY(double y) { return static_cast<float>(y / kPosStd); }
float Norm(double v, double std) { return static_cast<float>(v / std); }

Vec2 Rotate(const Vec2& v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

int TypeIndex(AgentType type) {
  switch (type) {
    case AgentType::kVehicle:
      return 0;
    case AgentType::kPedestrian:
      return 1;
    case AgentType::kBicycle:
      return 2;
    case AgentType::kStaticObject:
      return 3;
  }
  return 0;
}

int LightIndex(TrafficLightState state) {
  switch (state) {
    case TrafficLightState::kGreen:
      return 0;
    case TrafficLightState::kYellow:
      return 1;
    case TrafficLightState::kRed:
      return 2;
    case TrafficLightState::kUnknown:
      return 3;
  }
  return 3;
}

}  // namespace

bool FeatureOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (num_neighbours < 1 || num_static < 1 || num_lanes < 1 || num_route_lanes < 1) {
    return fail("num_neighbours, num_static, num_lanes and num_route_lanes must be >= 1");
  }
  if (history_frames < 1) return fail("history_frames must be >= 1");
  if (lane_points < 2) return fail("lane_points must be >= 2");
  if (future_poses < 1) return fail("future_poses must be >= 1");
  if (!(map_radius > 0.0) || lane_behind < 0.0 || !(lane_ahead > 0.0)) {
    return fail("map_radius and lane_ahead must be > 0, lane_behind >= 0");
  }
  if (max_vulnerable < 0) return fail("max_vulnerable must be >= 0");
  return true;
}

SceneFeatures SceneFeatures::Stack(const std::vector<SceneFeatures>& items) {
  auto cat = [&items](torch::Tensor SceneFeatures::*field) {
    std::vector<torch::Tensor> parts;
    parts.reserve(items.size());
    for (const SceneFeatures& item : items) parts.push_back(item.*field);
    return torch::cat(parts, 0);
  };
  SceneFeatures out;
  out.neighbours = cat(&SceneFeatures::neighbours);
  out.statics = cat(&SceneFeatures::statics);
  out.lanes = cat(&SceneFeatures::lanes);
  out.lane_speed = cat(&SceneFeatures::lane_speed);
  out.route_lanes = cat(&SceneFeatures::route_lanes);
  out.ego_current = cat(&SceneFeatures::ego_current);
  return out;
}

SceneFeatures SceneFeatures::Clone() const {
  return {neighbours.clone(), statics.clone(),     lanes.clone(),
          lane_speed.clone(), route_lanes.clone(), ego_current.clone()};
}

FeatureBuilder::FeatureBuilder(const FeatureOptions& options) : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("FeatureOptions: " + error);
  const auto f = torch::kFloat32;
  const int64_t pts = options_.lane_points;
  features_.neighbours =
      torch::zeros({1, options_.num_neighbours, options_.frames(), kNeighbourChannels}, f);
  features_.statics = torch::zeros({1, options_.num_static, kStaticChannels}, f);
  features_.lanes = torch::zeros({1, options_.num_lanes, pts, kLaneChannels}, f);
  features_.lane_speed = torch::zeros({1, options_.num_lanes, 2}, f);
  features_.route_lanes = torch::zeros({1, options_.num_route_lanes, pts, kLaneChannels}, f);
  features_.ego_current = torch::zeros({1, options_.ego_dim()}, f);
}

const SceneFeatures& FeatureBuilder::Build(const PlannerInput& input) {
  origin_ = input.ego.pose;
  features_.neighbours.zero_();
  features_.statics.zero_();
  features_.lanes.zero_();
  features_.lane_speed.zero_();
  features_.route_lanes.zero_();
  float* ego = features_.ego_current.data_ptr<float>();
  ego[0] = NormX(0.0);
  ego[1] = 0.0f;
  ego[2] = 1.0f;
  ego[3] = 0.0f;
  if (options_.ego_dynamics) {
    ego[4] = Norm(input.ego.vx, kSpeedStd);
    ego[5] = Norm(input.ego.ax, kAccelStd);
  }
  BuildNeighbours(input);
  BuildLanes(input);
  return features_;
}

void FeatureBuilder::BuildNeighbours(const PlannerInput& input) {
  agent_order_.clear();
  for (int i = 0; i < static_cast<int>(input.agents.size()); ++i) {
    const ObservedAgent& agent = input.agents[i];
    if (agent.history.empty() || !agent.current().valid) continue;
    const double d = (agent.current().position() - origin_.position()).norm();
    if (d <= options_.map_radius) agent_order_.emplace_back(d, i);
  }
  std::sort(agent_order_.begin(), agent_order_.end());
  const int frames = options_.frames();
  float* neighbours = features_.neighbours.data_ptr<float>();
  float* statics = features_.statics.data_ptr<float>();
  int num_agents = 0, num_vulnerable = 0, num_static = 0;
  for (const auto& [distance, index] : agent_order_) {
    const ObservedAgent& agent = input.agents[index];
    if (agent.type == AgentType::kStaticObject) {
      if (num_static >= options_.num_static) continue;
      const Pose2 p =
          ToLocal(origin_, Pose2{agent.current().x, agent.current().y, agent.current().heading});
      float* row = statics + num_static++ * kStaticChannels;
      row[0] = NormX(p.x);
      row[1] = NormY(p.y);
      row[2] = static_cast<float>(std::cos(p.heading));
      row[3] = static_cast<float>(std::sin(p.heading));
      row[4] = Norm(agent.width, kSizeStd);
      row[5] = Norm(agent.length, kSizeStd);
      row[9] = 1.0f;  // generic object: the scene model has no finer static classes
      continue;
    }
    if (num_agents >= options_.num_neighbours) continue;
    if (IsVulnerable(agent.type)) {
      if (num_vulnerable >= options_.max_vulnerable) continue;
      ++num_vulnerable;
    }
    float* block = neighbours + num_agents++ * frames * kNeighbourChannels;
    const int history = static_cast<int>(agent.history.size());
    for (int f = 0; f < frames; ++f) {
      const int h = history - frames + f;
      if (h < 0 || !agent.history[h].valid) continue;
      const AgentState& s = agent.history[h];
      const Pose2 p = ToLocal(origin_, Pose2{s.x, s.y, s.heading});
      const Vec2 v = Rotate(Vec2(s.vx, s.vy), -origin_.heading);
      float* row = block + f * kNeighbourChannels;
      row[0] = NormX(p.x);
      row[1] = NormY(p.y);
      row[2] = static_cast<float>(std::cos(p.heading));
      row[3] = static_cast<float>(std::sin(p.heading));
      row[4] = Norm(v.x(), kSpeedStd);
      row[5] = Norm(v.y(), kSpeedStd);
      row[6] = Norm(agent.width, kSizeStd);
      row[7] = Norm(agent.length, kSizeStd);
      row[8 + TypeIndex(agent.type)] = 1.0f;
    }
  }
}

void FeatureBuilder::BuildLanes(const PlannerInput& input) {
  if (input.map == nullptr) return;
  const Vec2 ego = origin_.position();
  auto collect = [&](auto&& lanes_of) {
    candidates_.clear();
    lanes_of([&](const Lane& lane) {
      if (lane.centerline.empty()) return;
      const PolylineProjection proj = lane.centerline.Project(ego);
      const double d = (lane.centerline.PointAt(proj.arc_length) - ego).norm();
      if (d <= options_.map_radius) candidates_.push_back({d, &lane, proj.arc_length});
    });
    std::sort(
        candidates_.begin(), candidates_.end(), [](const LaneCandidate& a, const LaneCandidate& b) {
          return a.distance < b.distance || (a.distance == b.distance && a.lane->id < b.lane->id);
        });
  };
  const int row_size = options_.lane_points * kLaneChannels;
  collect([&](auto&& add) {
    for (const Lane& lane : input.map->lanes) add(lane);
  });
  const int num_lanes = std::min<int>(options_.num_lanes, candidates_.size());
  float* lanes = features_.lanes.data_ptr<float>();
  float* speed = features_.lane_speed.data_ptr<float>();
  for (int i = 0; i < num_lanes; ++i) {
    WriteLane(input, candidates_[i], lanes + i * row_size, speed + 2 * i);
  }
  if (input.route == nullptr) return;
  collect([&](auto&& add) {
    for (int id : input.route->lane_ids) {
      if (const Lane* lane = input.map->FindLane(id)) add(*lane);
    }
  });
  const int num_route = std::min<int>(options_.num_route_lanes, candidates_.size());
  float* route = features_.route_lanes.data_ptr<float>();
  for (int i = 0; i < num_route; ++i) {
    WriteLane(input, candidates_[i], route + i * row_size, nullptr);
  }
}

void FeatureBuilder::WriteLane(const PlannerInput& input, const LaneCandidate& c, float* row,
                               float* speed) {
  const Lane& lane = *c.lane;
  const Polyline& line = lane.centerline;
  const double s0 = std::max(0.0, c.s_closest - options_.lane_behind);
  const double s1 = std::min(line.length(), c.s_closest + options_.lane_ahead);
  const int n = options_.lane_points;
  const int light = LightIndex(input.LightState(lane.id));
  Vec2 previous = Vec2::Zero();
  for (int k = 0; k < n; ++k) {
    const double s = s0 + (s1 - s0) * k / (n - 1);
    const Vec2 p = ToLocal(origin_, line.PointAt(s));
    const double heading = line.HeadingAt(s) - origin_.heading;
    const Vec2 left = 0.5 * lane.width * Vec2(-std::sin(heading), std::cos(heading));
    float* point = row + k * kLaneChannels;
    point[0] = NormX(p.x());
    point[1] = NormY(p.y());
    point[4] = Norm(left.x(), kPosStd);
    point[5] = Norm(left.y(), kPosStd);
    point[6] = Norm(-left.x(), kPosStd);
    point[7] = Norm(-left.y(), kPosStd);
    point[8 + light] = 1.0f;
    if (k > 0) {
      float* prev = row + (k - 1) * kLaneChannels;
      prev[2] = Norm(p.x() - previous.x(), kPosStd);
      prev[3] = Norm(p.y() - previous.y(), kPosStd);
      if (k == n - 1) {
        point[2] = prev[2];
        point[3] = prev[3];
      }
    }
    previous = p;
  }
  if (speed != nullptr) {
    speed[0] = Norm(lane.speed_limit, kPosStd);
    speed[1] = lane.speed_limit > 0.0 ? 1.0f : 0.0f;
  }
}

}  // namespace g2dp
