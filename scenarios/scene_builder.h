// Helpers that type builders (scenario_types_*.cc) use to assemble one scene: a layout, the ego
// with its expert, traffic placed without overlaps, pedestrians, parked vehicles and objects.
// All placement happens at frame 0 (the first history frame).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "scenarios/expert_driver.h"
#include "scenarios/road_layout.h"
#include "scenarios/sampling.h"
#include "scenarios/traffic_idm.h"

namespace g2dp {

// What a scenario's situation check needs to know beyond the scenario itself.
struct ScenarioFacts {
  int lead_id = -1;        // the lead vehicle the situation is about
  int pedestrian_id = -1;  // the crossing or jaywalking pedestrian
  int parked_id = -1;      // the parked vehicle to nudge around
  int connector_id = -1;   // the ego's intersection connector
  Turn turn = Turn::kStraight;
  int lane_change_direction = 0;  // +1 left, -1 right
  int dropped_lane_id = -1;       // the tapered lane the ego starts on (lane drop), -1 none
  std::vector<int> bay_vehicle_ids;
  std::vector<std::string> tags;  // added to the scenario's tags (e.g. "lane_drop")
};

struct SceneOptions {
  double difficulty = 0.0;             // 0 ordinary, 1 hard (denser, faster, later, ruder)
  double imperfect_agent_share = 0.1;  // share of agents that drive imperfectly
  double lane_width = 0.0;             // m; > 0 overrides the layout's (domain randomisation)
  // Domain randomisation: the traffic's IDM time headway ~ U[headway_min, headway_max] (s) for
  // vehicles that do not drive imperfectly, and FillLane's density scaled by density_scale.
  double headway_min = 1.0;
  double headway_max = 2.0;
  double density_scale = 1.0;
};

class SceneBuilder {
 public:
  SceneBuilder(Sampler& rng, const SceneOptions& options, bool imperfect_expert);

  Sampler& rng() { return rng_; }
  double difficulty() const { return options_.difficulty; }
  // The lane width a layout must use, 0 when the type's own.
  double lane_width() const { return options_.lane_width; }
  RoadLayout& layout() { return *layout_; }
  void SetLayout(RoadLayout layout) { layout_ = std::make_unique<RoadLayout>(std::move(layout)); }
  std::unique_ptr<RoadLayout> TakeLayout() { return std::move(layout_); }

  std::shared_ptr<const LanePath> Path(const std::vector<int>& lanes) const;
  int NextId() { return next_id_++; }

  // A vehicle (car, or a truck / bus when `long_vehicle`) on `path` at centre arc length s.
  Actor Vehicle(const std::shared_ptr<const LanePath>& path, double s, double v,
                bool long_vehicle = false);
  Actor Cyclist(const std::shared_ptr<const LanePath>& path, double s, double v);
  // A parked vehicle or static object standing at a pose.
  Actor Parked(const Pose2& pose, double length, double width, AgentType type);
  // Adds the actor unless its box comes within `clearance` of one already placed.
  bool Place(Actor actor, double clearance = 0.5);
  // Fills [s0, s1] of `path` with vehicles at about `per_100m` vehicles per 100 m, moving at
  // about `speed`; `long_share` of them long vehicles. Returns how many were placed.
  int FillLane(const std::shared_ptr<const LanePath>& path, double s0, double s1, double speed,
               double per_100m, double long_share = 0.05);
  // Removes the vehicles (not the ego) within `radius` of `point` that drive towards it.
  void RemoveApproaching(const Vec2& point, double radius);
  // Walkers along walkways (not crossing any lane).
  void AddWalkers(int count);
  // A pedestrian crossing at `crossing` (reversed: from `to` to `from`).
  Pedestrian Crosser(const Crossing& crossing, bool reversed, double earliest_start);
  void AddPedestrian(Pedestrian p) { pedestrians_.push_back(std::move(p)); }

  // The ego on `path` with its rear axle at s, speed v.
  void SetEgo(const std::shared_ptr<const LanePath>& path, double s, double v);
  ExpertStyle& style() { return style_; }
  ExpertPlan& plan() { return plan_; }
  Actor& ego() { return ego_; }
  ScenarioFacts& facts() { return facts_; }
  std::vector<Actor>& vehicles() { return vehicles_; }
  std::vector<Pedestrian>& pedestrians() { return pedestrians_; }
  // Speed limit drawn in km/h steps of 10 from [lo, hi] km/h, in m/s.
  double SpeedLimit(int lo_kmh, int hi_kmh);

 private:
  Sampler& rng_;
  SceneOptions options_;
  std::unique_ptr<RoadLayout> layout_;
  std::vector<Actor> vehicles_;
  std::vector<Pedestrian> pedestrians_;
  std::vector<OrientedBox> placed_;
  Actor ego_;
  bool has_ego_ = false;
  ExpertStyle style_;
  ExpertPlan plan_;
  ScenarioFacts facts_;
  int next_id_ = 1;
};

}  // namespace g2dp
