// The joint traffic simulation that records every scenario: vehicles and cyclists driven by the
// Intelligent Driver Model with MOBIL-like lane changes, parked vehicles and static objects,
// pedestrians walking and crossing, traffic lights, and the expert ego (expert_driver.h), all
// stepped together at dt so that the agents' logs are recorded while they react to the expert.
//
// IDM with several leads i (gap s_i, speed v_i):
//   a = a_max [1 - (v / v0)^4 - max_i (s*_i / s_i)^2],  s*_i = s0 + max(0, v T + v (v - v_i) / (2
//   sqrt(a_max b))),
// clipped to [-max_decel, a_max]. The desired speed v0 is capped by curves ahead:
//   v0 <= min_{s'} sqrt(v_c(s')^2 + 2 b (s' - s)),  v_c = sqrt(a_lat / |kappa(s')|).
// A lead is anything whose box overlaps the actor's corridor (its path with its lateral offset
// profile, widened by its half width and a margin) ahead of its front: vehicles, the ego, parked
// vehicles, static objects, pedestrians crossing (predicted a few seconds ahead), stop lines of
// red (or, when it can still stop comfortably, yellow) lights, and the end of a dropped lane.
#pragma once

#include <array>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <vector>

#include "core/agent.h"
#include "scenarios/lane_path.h"
#include "scenarios/road_layout.h"

namespace g2dp {

struct IdmParams {
  double desired_speed = 13.0;         // m/s
  double time_headway = 1.5;           // s
  double min_gap = 2.0;                // m
  double max_accel = 1.5;              // m/s^2
  double comfort_decel = 2.0;          // m/s^2
  double max_decel = 6.0;              // m/s^2
  double curve_lat_accel = 3.0;        // m/s^2 used for curve speeds
  double politeness = 0.3;             // MOBIL politeness
  double lane_change_threshold = 0.4;  // m/s^2 advantage needed for a discretionary change
  double lane_change_time = 4.0;       // s
  double safe_decel = 2.0;  // largest deceleration a lane change may impose on the new follower
  bool lane_changes = true;
  double lateral_bias = 0.0;  // m, offset from the lane centre (left positive)
};

// A vehicle-like road user: follows a LanePath. Its reference point is the box centre for
// agents (front = rear = length / 2) and the rear axle for the ego.
struct Actor {
  int id = -1;
  AgentType type = AgentType::kVehicle;
  double length = 4.6;
  double width = 1.9;
  double front = 2.3;  // reference point to front bumper
  double rear = 2.3;   // reference point to rear bumper
  bool ego = false;
  bool stationary = false;  // parked vehicle or static object: never moves
  bool imperfect = false;
  IdmParams idm;
  std::shared_ptr<const LanePath> path;
  LateralProfile lateral;
  double s = 0.0;
  double v = 0.0;
  double a = 0.0;
  bool active = true;
  // Scripts (times in s from the scenario start).
  double stop_time = std::numeric_limits<double>::infinity();  // brake to a stop from this time
  double stop_decel = 2.0;
  double resume_time = std::numeric_limits<double>::infinity();
  double slow_time = std::numeric_limits<double>::infinity();  // change desired speed at this time
  double slow_speed = 0.0;
  double cut_in_time =
      std::numeric_limits<double>::infinity();  // forced lane change from this time
  int cut_in_direction = 0;                     // +1 left, -1 right
  double last_lane_change = -1e9;
  mutable std::map<int, bool> go_on_yellow;  // connector id -> decided to go through a yellow light
  std::vector<AgentState> log;
  std::vector<int> lane_log;  // lane under the box centre per frame (recorded for the ego)

  Pose2 Pose() const;  // reference-point pose
  OrientedBox Box() const;
  Vec2 Center() const { return Box().center; }
};

struct Pedestrian {
  int id = -1;
  double length = 0.6;
  double width = 0.65;
  Polyline path;
  double speed = 1.3;
  double progress = 0.0;
  double earliest_start = -100.0;  // s
  bool crossing = false;           // crosses vehicle paths: waits for a safe gap before starting
  bool started = false;
  double start_time = std::numeric_limits<double>::infinity();
  double ego_decel = 2.5;    // deceleration the ego must be able to stop with when it starts
  double other_decel = 2.5;  // the same for every other vehicle
  double trigger_ego_distance = -1.0;  // > 0: only start once the ego is this close to the crossing
  std::vector<AgentState> log;

  Vec2 Position() const { return path.PointAt(progress); }
  double Heading() const { return path.HeadingAt(progress); }
  bool Walking() const { return started && progress < path.length(); }
  OrientedBox Box() const;
};

// Something to keep a gap to: `gap` from the actor's front to the obstacle, `speed` along the path.
struct Obstacle {
  double gap = 0.0;
  double speed = 0.0;
  int actor = -1;  // index into vehicles(), -1 for lights, pedestrians and lane ends
};

double IdmAccel(const IdmParams& p, double v, double v0, const std::vector<Obstacle>& obstacles);

class TrafficSim {
 public:
  using EgoController = std::function<double(TrafficSim& sim, Actor& ego, int frame, double t)>;

  TrafficSim(const RoadLayout& layout, int num_frames, int history_frames, double dt);

  int AddVehicle(Actor actor);
  int AddPedestrian(Pedestrian pedestrian);
  // The ego is vehicle index ego_index(); its acceleration comes from `controller`.
  int SetEgo(Actor ego, EgoController controller);
  void Run();

  const RoadLayout& layout() const { return layout_; }
  std::vector<Actor>& vehicles() { return vehicles_; }
  const std::vector<Actor>& vehicles() const { return vehicles_; }
  const std::vector<Pedestrian>& pedestrians() const { return pedestrians_; }
  int ego_index() const { return ego_index_; }
  int frame() const { return frame_; }
  double dt() const { return dt_; }
  double Time(int frame) const { return (frame - history_frames_) * dt_; }

  // Leads of `self` (see the file comment). `horizon` > 0 adds other vehicles and pedestrians at
  // their positions predicted `horizon` seconds ahead (privileged knowledge of their plans).
  void CollectObstacles(const Actor& self, double horizon, std::vector<Obstacle>* out) const;
  // Curve-capped desired speed of `self` (see the file comment); `max_yaw_rate` > 0 also caps
  // v |kappa| (rad/s).
  double CurveSpeed(const Actor& self, double v0, double max_yaw_rate) const;
  // The stricter cap the expert ego drives by, so that the LQR tracker of the closed-loop
  // simulation can follow its log: for every point ds ahead (0.5 m steps over the braking preview)
  // the curve speed vc = min(sqrt(a_lat / k), yaw_rate / k, steer_rate (1 + (L k)^2) / (L |dk/ds|))
  // (the last keeps L v dk/ds / (1 + (L k)^2), the steering rate of a bicycle with wheel base L on
  // the path, below steer_rate) must stay reachable at `decel`: v0 <= sqrt(vc^2 + 2 decel ds).
  struct CurveLimits {
    double lat_accel = 2.2;     // m/s^2
    double yaw_rate = 0.65;     // rad/s
    double steer_rate = 0.35;   // rad/s; <= 0: none
    double wheel_base = 3.089;  // m
    double decel = 1.0;         // m/s^2 of the preview
  };
  double ExpertCurveSpeed(const Actor& self, double v0, const CurveLimits& limits) const;
  // The path continuing in the lane next to `lane_id` (+1 left, -1 right); nullptr when none.
  std::shared_ptr<const LanePath> NeighborPath(int lane_id, int direction) const;
  // Tries a lane change of `self` onto `target` with the given follower-deceleration limit and
  // gap; when safe (and `execute`), switches the path with a min-jerk lateral ramp. Returns the
  // actor's IDM acceleration on the target path (-inf when unsafe).
  double TryLaneChange(Actor& self, const std::shared_ptr<const LanePath>& target,
                       double safe_decel, double duration, bool execute);
  // Pose of the actor predicted tau seconds ahead at constant speed along its plan.
  Pose2 PredictedPose(const Actor& actor, double tau) const;
  // True when the actor's path ends in a dropped lane within `distance` of its front.
  bool DeadEndAhead(const Actor& self, double distance) const;

 private:
  void Record(int frame);
  double AgentAccel(Actor& actor, double t);
  void MaybeChangeLane(Actor& actor, double t);
  void StepPedestrians(double t);
  bool SafeToCross(const Pedestrian& p) const;
  void ObstaclesFromVehicle(const Actor& self, const Vec2& self_pos, const Vec2& self_dir,
                            const Actor& other, int index, const Pose2& pose, const Vec2& center,
                            double lookahead, std::vector<Obstacle>* out) const;
  void RefreshPoses();

  const RoadLayout& layout_;
  int num_frames_;
  int history_frames_;
  double dt_;
  int frame_ = 0;
  std::vector<Actor> vehicles_;
  std::vector<Pedestrian> pedestrians_;
  int ego_index_ = -1;
  EgoController ego_controller_;
  std::vector<Pose2> poses_;   // reference-point pose of every vehicle at the current frame
  std::vector<Vec2> centers_;  // box centre of every vehicle at the current frame
  mutable std::map<std::pair<int, int>, std::shared_ptr<const LanePath>> neighbor_paths_;
  // Road lane id -> {direction (+1 forward, -1 backward), section, index}.
  std::map<int, std::array<int, 3>> lane_slot_;
};

}  // namespace g2dp
