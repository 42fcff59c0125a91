// What an energy term is built from for one planning call: the ego frame, the vehicle, the shared
// cost volume, the map and route in the ego frame, and neighbour futures as boxes per future step.
//
// Frame: every geometric quantity here is in the ego frame of the call (origin at the current
// rear axle, x forward, y left), the frame of the cost volume and of the trajectories that energy
// terms evaluate. Terms copy the shared pointers they need, so a term outlives the context.
//
// Each term declares what it reads (ContextNeeds); a context holds only what was asked for, so a
// call whose terms read no futures builds none. One context is built per planning call and
// handed to the guidance strategy and to the refiner alike
// (experiments/assembly/planning_context.h).
//
//   ContextNeeds needs = NeedsOf(specs);  // guidance/energy_registry.h
//   EnergyContext ctx = MakeEnergyContext(input, cost_volume, 30, 0.1, EnergyContextOptions{},
//   needs); std::unique_ptr<WeightedSum> energy = BuildWeightedSum(ctx, specs);
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/agent.h"
#include "core/geometry.h"
#include "core/planner.h"

namespace g2dp {

class CostVolume;

// One neighbour's future boxes in the ego frame: boxes[tau] at time tau * dt after the call
// (tau = 0 is the current box), valid[tau] false where the future is unknown (left the log).
struct NeighbourFuture {
  int id = -1;
  AgentType type = AgentType::kVehicle;
  std::vector<OrientedBox> boxes;
  std::vector<bool> valid;
};

// Map geometry the map-based terms need, already in the ego frame and cropped to the call's reach.
struct EgoFrameMap {
  std::vector<Polygon> drivable_area;  // union of these polygons is drivable
  Polyline route_centerline;           // route lanes' centrelines joined, cropped around the ego
};

// What a consumer of the context (an energy term, a guidance strategy, a refiner's terms) reads.
struct ContextNeeds {
  bool cost_volume = false;        // psi (needs an occupancy predictor)
  bool oracle_futures = false;     // logged neighbour futures (privileged: reads the scenario)
  bool predicted_futures = false;  // constant-velocity neighbour futures
  bool map = false;                // ego-frame drivable area, route centreline, speed limit

  static ContextNeeds All() { return {true, true, true, true}; }
  ContextNeeds& operator|=(const ContextNeeds& other);
  bool operator==(const ContextNeeds& other) const;
  // "cost_volume, map" or "nothing".
  std::string ToString() const;
};

struct EnergyContext {
  Pose2 ego_pose;  // global pose of the ego frame's origin (current rear axle)
  VehicleParameters vehicle;
  double dt = 0.1;           // s between trajectory poses
  int horizon = 30;          // future poses per trajectory (pose count - 1)
  double speed_limit = 0.0;  // m/s at the ego's lane; 0 means unknown
  // Each member below is null unless a consumer declared the need (ContextNeeds).
  std::shared_ptr<const CostVolume> cost_volume;
  std::shared_ptr<const EgoFrameMap> map;  // also null when the input has no map
  // Neighbour futures, both over the same agents (the nearest valid now): `oracle` from the
  // scenario log (privileged; empty when the input carries no scenario), `predicted` by constant
  // velocity from the current state.
  std::shared_ptr<const std::vector<NeighbourFuture>> oracle_futures;
  std::shared_ptr<const std::vector<NeighbourFuture>> predicted_futures;
};

struct EnergyContextOptions {
  int max_neighbours = 32;         // nearest agents (by current centre distance) kept
  double neighbour_radius = 60.0;  // m; agents farther than this from the ego are dropped
  double map_radius = 80.0;        // m; drivable polygons with no point this close are dropped
  double route_behind = 20.0;      // m of route centreline kept behind the ego's projection
  double route_ahead = 150.0;      // m kept ahead of it
  bool include_static_objects = true;

  template <typename V>
  void Visit(V& v) {
    v("max_neighbours", max_neighbours, "nearest neighbours whose futures the context holds");
    v("neighbour_radius", neighbour_radius, "m, neighbours farther than this are dropped");
    v("map_radius", map_radius, "m, drivable-area polygons farther than this are dropped");
    v("route_behind", route_behind, "m of route centreline kept behind the ego");
    v("route_ahead", route_ahead, "m of route centreline kept ahead of the ego");
    v("include_static_objects", include_static_objects, "static objects count as neighbours");
  }
  bool IsValid(std::string* error) const;
};

// The context for one planning call, holding what `needs` asks for (`cost_volume` is stored as
// given). `horizon` and `dt` set the neighbour futures' length and step. Oracle futures come from
// input.scenario (agent states at frames input.frame + tau); predicted ones hold heading and
// propagate the current centre with the current velocity: c(tau) = c(0) + v * tau * dt.
EnergyContext MakeEnergyContext(const PlannerInput& input,
                                std::shared_ptr<const CostVolume> cost_volume, int horizon,
                                double dt, const EnergyContextOptions& options = {},
                                const ContextNeeds& needs = ContextNeeds::All());

// Constant-velocity futures of `agents` in the frame `ego_pose`, tau = 0..horizon: the box centre
// at (x + vx tau dt, y + vy tau dt), heading held. The one constant-velocity prediction of the
// toolkit (the refiners' clearance rows use it too).
std::vector<NeighbourFuture> ConstantVelocityFutures(const std::vector<ObservedAgent>& agents,
                                                     const Pose2& ego_pose, int horizon, double dt);
// Logged futures of the scenario agents with the given ids: box tau is the logged state at frame
// frame + round(tau * dt / scenario.dt), invalid where the log ends or the agent is unseen; in
// the frame `ego_pose`.
std::vector<NeighbourFuture> OracleFutures(const Scenario& scenario, const std::vector<int>& ids,
                                           int frame, const Pose2& ego_pose, int horizon,
                                           double dt);

// The map part of the context: drivable polygons and route centreline in the frame `ego_pose`.
EgoFrameMap MakeEgoFrameMap(const Map& map, const Route* route, const Pose2& ego_pose,
                            const EnergyContextOptions& options);

}  // namespace g2dp
