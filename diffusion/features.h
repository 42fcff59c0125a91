// The denoiser's scene features, built from a PlannerInput in one place (training, planning and
// the TorchScript contract all use this builder; docs/denoiser_contract.md lists the layout).
//
// Everything is ego-centric at the rear axle of the current ego pose and normalised as Diffusion
// Planner does (reference_planners.md 2.3): positions (x - 10) / 20, y / 20, cos / sin as is,
// offsets / 20, speeds / 10, accelerations / 2, box sizes / 5, speed limits / 20. Padded rows stay
// exactly zero (a row is valid when any entry is non-zero).
//
//   neighbours  [1, N=32, F, 11]  (x, y, cos, sin, vx, vy, width, length, vehicle, ped, bike),
//                                 F = 21 (2 s history + now) for G2DP, 1 for G2DP-dagger; the
//                                 nearest agents, at most 10 pedestrians + bicycles; oldest first.
//   statics     [1, 5, 10]        (x, y, cos, sin, width, length, czone, barrier, cone, generic)
//   lanes       [1, 70, 20, 12]   (x, y, dx, dy, left - c (2), right - c (2), green, yellow, red,
//                                 unknown) along a slice of each centreline near the ego
//   lane_speed  [1, 70, 2]        (speed limit / 20, has speed limit)
//   route_lanes [1, 25, 20, 12]   the same for lanes of the route
//   ego_current [1, 4 or 6]       (x, y, cos, sin) = (-0.5, 0, 1, 0), plus (speed / 10,
//                                 acceleration / 2) when ego_dynamics
#pragma once

#include <torch/torch.h>

#include <string>
#include <vector>

#include "core/planner.h"

namespace g2dp {

struct FeatureOptions {
  int num_neighbours = 32;
  int max_vulnerable = 10;
  bool neighbour_history = true;  // false: G2DP-dagger (current states only)
  int history_frames = 21;        // frames per neighbour when neighbour_history
  int num_static = 5;
  int num_lanes = 70;
  int lane_points = 20;
  int num_route_lanes = 25;
  double map_radius = 100.0;  // m, lanes / agents beyond are ignored
  double lane_behind = 20.0;  // m of centreline kept behind the closest point
  double lane_ahead = 60.0;   // m kept ahead of it
  bool ego_dynamics = false;  // add ego speed and acceleration to ego_current
  int future_poses = 30;      // T, poses after pose 0

  template <typename V>
  void Visit(V& v) {
    v("num_neighbours", num_neighbours, "neighbour agents encoded");
    v("max_vulnerable", max_vulnerable, "at most this many pedestrians + bicycles");
    v("neighbour_history", neighbour_history, "2 s neighbour history (G2DP); false = G2DP-dagger");
    v("history_frames", history_frames, "history frames incl. the current one (21 = 2 s)");
    v("num_static", num_static, "static objects encoded");
    v("num_lanes", num_lanes, "lanes encoded");
    v("lane_points", lane_points, "points per lane");
    v("num_route_lanes", num_route_lanes, "route lanes encoded");
    v("map_radius", map_radius, "m, query radius for lanes and agents");
    v("lane_behind", lane_behind, "m of each lane kept behind its closest point to the ego");
    v("lane_ahead", lane_ahead, "m of each lane kept ahead of its closest point");
    v("ego_dynamics", ego_dynamics, "add ego speed and acceleration to the ego input");
    v("future_poses", future_poses, "planned poses after the current one (10 Hz)");
  }
  bool IsValid(std::string* error) const;

  int frames() const { return neighbour_history ? history_frames : 1; }
  int ego_dim() const { return ego_dynamics ? 6 : 4; }
  int num_poses() const { return future_poses + 1; }
};

constexpr int kNeighbourChannels = 11;
constexpr int kStaticChannels = 10;
constexpr int kLaneChannels = 12;

struct SceneFeatures {
  torch::Tensor neighbours, statics, lanes, lane_speed, route_lanes, ego_current;

  // Stacks single-scene features along the batch dimension.
  static SceneFeatures Stack(const std::vector<SceneFeatures>& items);
  SceneFeatures Clone() const;
  int64_t batch() const { return ego_current.size(0); }
};

class FeatureBuilder {
 public:
  explicit FeatureBuilder(const FeatureOptions& options = {});

  // Features of one planning call (batch 1). The tensors view buffers owned by the builder and
  // are overwritten by the next Build; Clone() them to keep them.
  const SceneFeatures& Build(const PlannerInput& input);

  const FeatureOptions& options() const { return options_; }

 private:
  struct LaneCandidate {
    double distance;
    const Lane* lane;
    double s_closest;
  };
  void BuildNeighbours(const PlannerInput& input);
  void BuildLanes(const PlannerInput& input);
  void WriteLane(const PlannerInput& input, const LaneCandidate& c, float* row, float* speed);

  FeatureOptions options_;
  SceneFeatures features_;
  Pose2 origin_;
  std::vector<LaneCandidate> candidates_;
  std::vector<std::pair<double, int>> agent_order_;
};

}  // namespace g2dp
