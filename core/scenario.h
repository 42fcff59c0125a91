// A scenario: map, agents, ego start and (when known) expert log, route and goal, at 10 Hz.
//
// Time base: frame k is at time t_k = (k - history_frames) * dt, so frame `history_frames` is the
// scenario start (t = 0) and the frames before it are the observed history (2 s by default).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/agent.h"
#include "core/map.h"

namespace g2dp {

// The route is an ordered list of lane ids (lanes and connectors) from the ego start to the goal.
struct Route {
  std::vector<int> lane_ids;
  Pose2 goal;                          // goal pose (rear axle)
  std::optional<Polygon> goal_region;  // optional region the ego should reach
};

// The route run on past its last lane, for what a planner is shown: lane successors are appended,
// at each fork the one whose start heading turns least from the end of the lane before (straight
// on), until at least `length` m of centreline are appended, the map ends or a lane would repeat.
// The goal stays the route's. length <= 0 or an unknown last lane: the route unchanged.
// Recorded scenes end their route at the recorded ego's last lane, often 20-100 m ahead, where
// nuPlan's routes (and the procedural suites') run on for hundreds of metres.
Route ContinuedRoute(const Map& map, const Route& route, double length);

struct Scenario {
  static constexpr int kFormatVersion = 1;

  std::string id;
  std::string type;  // one of nuPlan's 14 types, interPlan's, or free text for imported data
  std::vector<std::string> tags;  // e.g. "imperfect_expert"
  std::uint64_t seed = 0;
  double dt = 0.1;
  int history_frames = 20;
  int num_frames = 0;  // history + start + future frames; every agent has this many states

  Map map;
  std::vector<Agent> agents;
  VehicleParameters ego_vehicle;
  EgoState ego_initial;              // ego at the start frame
  std::vector<EgoState> expert_log;  // one per frame when known, empty otherwise
  Route route;

  int start_frame() const { return history_frames; }
  int last_frame() const { return num_frames - 1; }
  double duration() const { return (num_frames - 1 - history_frames) * dt; }
  double TimeOf(int frame) const { return (frame - history_frames) * dt; }
  bool has_expert_log() const { return !expert_log.empty(); }
  bool HasTag(const std::string& tag) const;
  const Agent* FindAgent(int id) const;
};

}  // namespace g2dp
