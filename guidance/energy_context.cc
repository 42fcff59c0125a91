// Building the per-call energy context (see energy_context.h).
#include "guidance/energy_context.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/scenario.h"
#include "occupancy/cost_volume.h"

namespace g2dp {
namespace {

OrientedBox BoxInFrame(const Pose2& frame, double x, double y, double heading, double length,
                       double width) {
  OrientedBox box;
  box.center = ToLocal(frame, Vec2(x, y));
  box.heading = WrapAngle(heading - frame.heading);
  box.length = length;
  box.width = width;
  return box;
}

// Indices of the agents kept: valid now, within the radius, nearest first, at most max_count.
std::vector<int> NearestAgents(const std::vector<ObservedAgent>& agents, const Pose2& ego,
                               const EnergyContextOptions& options) {
  std::vector<std::pair<double, int>> ranked;
  for (int i = 0; i < static_cast<int>(agents.size()); ++i) {
    const ObservedAgent& agent = agents[i];
    if (agent.history.empty() || !agent.current().valid) continue;
    if (!options.include_static_objects && agent.type == AgentType::kStaticObject) continue;
    const double d = (agent.current().position() - ego.position()).norm();
    if (d <= options.neighbour_radius) ranked.emplace_back(d, i);
  }
  std::sort(ranked.begin(), ranked.end());
  if (static_cast<int>(ranked.size()) > options.max_neighbours) {
    ranked.resize(options.max_neighbours);
  }
  std::vector<int> kept;
  for (const auto& entry : ranked) kept.push_back(entry.second);
  return kept;
}

bool PolygonNear(const Polygon& polygon, double radius) {
  for (const Vec2& p : polygon) {
    if (p.norm() <= radius) return true;
  }
  return Contains(polygon, Vec2::Zero());
}

Polyline RouteCenterline(const Map& map, const Route& route, const Pose2& ego_pose,
                         const EnergyContextOptions& options) {
  std::vector<Vec2> points;
  for (int lane_id : route.lane_ids) {
    const Lane* lane = map.FindLane(lane_id);
    if (lane == nullptr) continue;
    for (const Vec2& p : lane->centerline.points()) points.push_back(ToLocal(ego_pose, p));
  }
  Polyline full(std::move(points));
  if (full.empty()) return full;
  const double s0 = full.Project(Vec2::Zero()).arc_length;
  return full.Slice(s0 - options.route_behind, s0 + options.route_ahead);
}

}  // namespace

ContextNeeds& ContextNeeds::operator|=(const ContextNeeds& other) {
  cost_volume = cost_volume || other.cost_volume;
  oracle_futures = oracle_futures || other.oracle_futures;
  predicted_futures = predicted_futures || other.predicted_futures;
  map = map || other.map;
  return *this;
}

bool ContextNeeds::operator==(const ContextNeeds& other) const {
  return cost_volume == other.cost_volume && oracle_futures == other.oracle_futures &&
         predicted_futures == other.predicted_futures && map == other.map;
}

std::string ContextNeeds::ToString() const {
  std::string out;
  const auto add = [&out](bool need, const char* name) {
    if (!need) return;
    if (!out.empty()) out += ", ";
    out += name;
  };
  add(cost_volume, "cost_volume");
  add(oracle_futures, "oracle_futures");
  add(predicted_futures, "predicted_futures");
  add(map, "map");
  return out.empty() ? "nothing" : out;
}

bool EnergyContextOptions::IsValid(std::string* error) const {
  if (max_neighbours < 0) {
    *error = "max_neighbours must be >= 0, got " + std::to_string(max_neighbours);
    return false;
  }
  if (!(neighbour_radius > 0.0) || !(map_radius > 0.0)) {
    *error = "neighbour_radius and map_radius must be > 0";
    return false;
  }
  if (!(route_behind >= 0.0) || !(route_ahead > 0.0)) {
    *error = "route_behind must be >= 0 and route_ahead > 0";
    return false;
  }
  return true;
}

std::vector<NeighbourFuture> ConstantVelocityFutures(const std::vector<ObservedAgent>& agents,
                                                     const Pose2& ego_pose, int horizon,
                                                     double dt) {
  std::vector<NeighbourFuture> futures;
  futures.reserve(agents.size());
  for (const ObservedAgent& agent : agents) {
    const AgentState& now = agent.current();
    NeighbourFuture future;
    future.id = agent.id;
    future.type = agent.type;
    future.boxes.reserve(horizon + 1);
    for (int tau = 0; tau <= horizon; ++tau) {
      future.boxes.push_back(BoxInFrame(ego_pose, now.x + now.vx * tau * dt,
                                        now.y + now.vy * tau * dt, now.heading, agent.length,
                                        agent.width));
    }
    future.valid.assign(horizon + 1, true);
    futures.push_back(std::move(future));
  }
  return futures;
}

std::vector<NeighbourFuture> OracleFutures(const Scenario& scenario, const std::vector<int>& ids,
                                           int frame, const Pose2& ego_pose, int horizon,
                                           double dt) {
  std::vector<NeighbourFuture> futures;
  const double frames_per_step = dt / scenario.dt;
  for (int id : ids) {
    const Agent* agent = scenario.FindAgent(id);
    if (agent == nullptr) continue;
    NeighbourFuture future;
    future.id = id;
    future.type = agent->type;
    future.boxes.resize(horizon + 1);
    future.valid.assign(horizon + 1, false);
    for (int tau = 0; tau <= horizon; ++tau) {
      const int f = frame + static_cast<int>(std::lround(tau * frames_per_step));
      if (f < 0 || f >= static_cast<int>(agent->states.size()) || !agent->ValidAt(f)) continue;
      const AgentState& s = agent->states[f];
      future.boxes[tau] = BoxInFrame(ego_pose, s.x, s.y, s.heading, agent->length, agent->width);
      future.valid[tau] = true;
    }
    futures.push_back(std::move(future));
  }
  return futures;
}

EgoFrameMap MakeEgoFrameMap(const Map& map, const Route* route, const Pose2& ego_pose,
                            const EnergyContextOptions& options) {
  EgoFrameMap out;
  for (const Polygon& polygon : map.drivable_area) {
    Polygon local;
    local.reserve(polygon.size());
    for (const Vec2& p : polygon) local.push_back(ToLocal(ego_pose, p));
    if (PolygonNear(local, options.map_radius)) out.drivable_area.push_back(std::move(local));
  }
  if (route != nullptr) out.route_centerline = RouteCenterline(map, *route, ego_pose, options);
  return out;
}

namespace {

// The requested neighbour futures of the nearest agents into `ctx`.
void AddFutures(const PlannerInput& input, const EnergyContextOptions& options,
                const ContextNeeds& needs, EnergyContext* ctx) {
  const std::vector<int> kept = NearestAgents(input.agents, ctx->ego_pose, options);
  std::vector<ObservedAgent> selected;
  std::vector<int> ids;
  for (int i : kept) {
    selected.push_back(input.agents[i]);
    ids.push_back(input.agents[i].id);
  }
  if (needs.predicted_futures) {
    ctx->predicted_futures = std::make_shared<const std::vector<NeighbourFuture>>(
        ConstantVelocityFutures(selected, ctx->ego_pose, ctx->horizon, ctx->dt));
  }
  if (needs.oracle_futures) {
    ctx->oracle_futures = std::make_shared<const std::vector<NeighbourFuture>>(
        input.scenario != nullptr
            ? OracleFutures(*input.scenario, ids, input.frame, ctx->ego_pose, ctx->horizon, ctx->dt)
            : std::vector<NeighbourFuture>{});
  }
}

}  // namespace

EnergyContext MakeEnergyContext(const PlannerInput& input,
                                std::shared_ptr<const CostVolume> cost_volume, int horizon,
                                double dt, const EnergyContextOptions& options,
                                const ContextNeeds& needs) {
  EnergyContext ctx;
  ctx.ego_pose = input.ego.pose;
  if (input.vehicle != nullptr) ctx.vehicle = *input.vehicle;
  ctx.dt = dt;
  ctx.horizon = horizon;
  ctx.cost_volume = std::move(cost_volume);
  if (needs.predicted_futures || needs.oracle_futures) AddFutures(input, options, needs, &ctx);
  if (needs.map && input.map != nullptr) {
    ctx.map = std::make_shared<const EgoFrameMap>(
        MakeEgoFrameMap(*input.map, input.route, ctx.ego_pose, options));
    const int lane = input.map->NearestLane(ctx.ego_pose.position(), ctx.ego_pose.heading);
    if (lane >= 0) ctx.speed_limit = input.map->FindLane(lane)->speed_limit;
  }
  return ctx;
}

}  // namespace g2dp
