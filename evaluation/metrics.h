// nuPlan's closed-loop metrics (nuplan_metrics.md section 2), usable on any ego trajectory
// against any agent boxes: the simulator feeds them the simulated history, a PDM-style refiner
// feeds them a proposal and predicted agents.
//
//   MetricInput in{&map_index, vehicle, ego_states, objects_per_step};
//   ExpertRoute expert = BuildExpertRoute(map_index, expert_centers);
//   MetricScores s = EvaluateMetrics(in, expert, MetricOptions{});
//
// Each metric is also callable on its own over a precomputed EgoGeometry.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/agent.h"
#include "evaluation/map_index.h"
#include "evaluation/route_extractor.h"

namespace g2dp {

// A box seen at one sample: id, type, box (centre pose) and velocity (global frame).
struct TrackedObject {
  int id = -1;
  AgentType type = AgentType::kVehicle;
  OrientedBox box;
  Vec2 velocity = Vec2::Zero();
  double speed() const { return velocity.norm(); }
};

struct MetricInput {
  const MapIndex* map = nullptr;
  VehicleParameters vehicle;
  std::vector<EgoState> ego;                        // samples, ego[i].time in s
  std::vector<std::vector<TrackedObject>> objects;  // objects[i] at sample i
};

// Thresholds of the spec; the defaults are nuPlan's.
struct MetricOptions {
  double stopped_speed = 0.05;          // m/s, collision classification
  double max_drivable_violation = 0.3;  // m
  double direction_compliance = 2.0;    // m
  double direction_violation = 6.0;     // m
  double direction_horizon = 1.0;       // s
  double progress_threshold = 2.0;      // m
  double making_progress_ratio = 0.2;
  double ttc_step = 0.1;             // s
  double ttc_horizon = 3.0;          // s
  double least_min_ttc = 0.95;       // s
  double ttc_stopped_speed = 0.005;  // m/s
  double max_overspeed = 2.23;       // m/s

  template <typename V>
  void Visit(V& v) {
    v("stopped_speed", stopped_speed, "collision: ego / track counts as stopped at or below (m/s)");
    v("max_drivable_violation", max_drivable_violation, "corner distance outside drivable (m)");
    v("direction_compliance", direction_compliance, "backward motion below this is compliant (m)");
    v("direction_violation", direction_violation, "backward motion from this is a violation (m)");
    v("direction_horizon", direction_horizon, "window of the backward-motion sum (s)");
    v("progress_threshold", progress_threshold, "progress floor of the ratio (m)");
    v("making_progress_ratio", making_progress_ratio, "ego_is_making_progress threshold");
    v("ttc_step", ttc_step, "TTC projection step (s)");
    v("ttc_horizon", ttc_horizon, "TTC projection horizon (s)");
    v("least_min_ttc", least_min_ttc, "TTC must exceed this at every sample (s)");
    v("ttc_stopped_speed", ttc_stopped_speed, "no TTC at or below this ego speed (m/s)");
    v("max_overspeed", max_overspeed, "speed-limit score normaliser (m/s)");
  }
  bool IsValid(std::string* error) const;
};

// Per-sample ego geometry and route objects shared by the metrics.
struct EgoGeometry {
  std::vector<Vec2> centers;
  std::vector<OrientedBox> boxes;
  std::vector<std::array<Vec2, 4>> corners;  // FL, RL, RR, FR
  RouteObjects center_route;
  std::vector<std::array<std::vector<int>, 4>> corner_routes;
  std::vector<char> in_common_lane;  // common_or_connected non-empty
};
EgoGeometry ComputeEgoGeometry(const MapIndex& map, const VehicleParameters& vehicle,
                               const std::vector<EgoState>& ego);

enum class CollisionType { kStoppedEgo, kStoppedTrack, kActiveFront, kActiveRear, kActiveLateral };
const char* CollisionTypeToString(CollisionType type);

struct Collision {
  int step = 0;
  int track_id = -1;
  AgentType track_type = AgentType::kVehicle;
  CollisionType type = CollisionType::kActiveFront;
  bool at_fault = false;
  double energy = 0.0;  // 0.5 sqrt(ve^2 + va^2 - 2 ve va cos(dtheta))
};

struct CollisionResult {
  double score = 1.0;
  std::vector<Collision> collisions;  // every first contact, at fault or not
  int at_fault_vehicle = 0, at_fault_vru = 0, at_fault_object = 0;
  std::vector<char> at_fault_step;  // per sample
};
// 2.1: first contacts per track, classified; score prod_g max(0, 1 - n_g / (thr_g + 1)).
CollisionResult NoAtFaultCollisions(const MetricInput& in, const EgoGeometry& geo,
                                    const MetricOptions& options = {});

// 2.2: 1 unless some corner is outside every lane / connector and the drivable area by >= 0.3 m
// (not counted when within 0.3 m of the centre's route objects). `max_violation` (m) per sample.
double DrivableAreaCompliance(const MapIndex& map, const EgoGeometry& geo,
                              const MetricOptions& options = {},
                              std::vector<double>* max_violation = nullptr);

struct DrivingDirectionResult {
  double score = 1.0;
  double max_backward = 0.0;  // m = |min_i P_i|
};
// 2.3: per-step progress along the first centre route object, summed over a 1 s window.
DrivingDirectionResult DrivingDirectionCompliance(const MapIndex& map, const EgoGeometry& geo,
                                                  const std::vector<EgoState>& ego,
                                                  const MetricOptions& options = {});

// The expert route of 2.4 and the expert's own progress along it.
struct ExpertRoute {
  RouteRoadblocks roadblocks;
  double expert_progress = 0.0;  // E
};
ExpertRoute BuildExpertRoute(const MapIndex& map, const std::vector<Vec2>& expert_centers);

struct ProgressResult {
  double ratio = 1.0;            // score of ego_progress_along_expert_route
  double ego_progress = 0.0;     // G
  double making_progress = 1.0;  // 2.5: ratio >= 0.2
};
ProgressResult ProgressAlongExpertRoute(const MapIndex& map, const EgoGeometry& geo,
                                        const ExpertRoute& expert,
                                        const MetricOptions& options = {});

struct TtcResult {
  double score = 1.0;
  double min_ttc = 0.0;     // min over samples (+inf when never projected to collide)
  std::vector<double> ttc;  // per sample
};
// 2.6: constant-velocity projection of ego and candidate tracks, elongated-box prefilter.
TtcResult TimeToCollisionWithinBound(const MetricInput& in, const EgoGeometry& geo,
                                     const CollisionResult& collisions,
                                     const MetricOptions& options = {});

struct SpeedLimitResult {
  double score = 1.0;
  double max_overspeed = 0.0;  // m/s
};
// 2.7: 1 - sum o_i dt / (2.23 T), floored at 0.
SpeedLimitResult SpeedLimitCompliance(const MapIndex& map, const EgoGeometry& geo,
                                      const std::vector<EgoState>& ego,
                                      const MetricOptions& options = {});

// The six comfort series of 2.8 (rounded to 8 decimals) and their bounds.
struct EgoComfortSeries {
  std::vector<double> lon_acceleration, lat_acceleration, lon_jerk, jerk, yaw_rate,
      yaw_acceleration;
};
EgoComfortSeries ComputeComfortSeries(const std::vector<EgoState>& ego,
                                      const VehicleParameters& vehicle);
struct ComfortResult {
  double score = 1.0;
  std::string first_violation;  // name of the first series out of bounds, "" when comfortable
};
ComfortResult EgoIsComfortable(const std::vector<EgoState>& ego, const VehicleParameters& vehicle);

// Every metric of one run and the scenario score of section 3.
struct MetricScores {
  double no_at_fault_collisions = 1.0;
  double drivable_area_compliance = 1.0;
  double driving_direction_compliance = 1.0;
  double making_progress = 1.0;
  double progress_along_route = 1.0;
  double ttc_within_bound = 1.0;
  double speed_limit_compliance = 1.0;
  double comfort = 1.0;
  double score = 1.0;
  // Details.
  int collisions = 0;
  int at_fault_collisions = 0;
  double min_ttc = 0.0;
  double ego_progress = 0.0;
  double expert_progress = 0.0;
  double max_backward = 0.0;
  double max_overspeed = 0.0;
  std::string comfort_violation;
};
// A metric of MetricScores by its column name (results CSV, tables).
struct MetricField {
  const char* name;
  double MetricScores::*value;
};
// The eight metrics of section 2 in the tables' order: the four multipliers, then the weighted.
inline constexpr std::array<MetricField, 8> kMetricFields = {{
    {"no_at_fault_collisions", &MetricScores::no_at_fault_collisions},
    {"drivable_area_compliance", &MetricScores::drivable_area_compliance},
    {"driving_direction_compliance", &MetricScores::driving_direction_compliance},
    {"making_progress", &MetricScores::making_progress},
    {"progress_along_route", &MetricScores::progress_along_route},
    {"ttc_within_bound", &MetricScores::ttc_within_bound},
    {"speed_limit_compliance", &MetricScores::speed_limit_compliance},
    {"comfort", &MetricScores::comfort},
}};

// Product of the four multipliers x (5 progress + 5 ttc + 4 speed + 2 comfort) / 16.
double ScenarioScore(const MetricScores& s);
// `collisions`, when given, receives the no-at-fault-collisions metric's contacts (2.1).
MetricScores EvaluateMetrics(const MetricInput& in, const ExpertRoute& expert,
                             const MetricOptions& options = {},
                             CollisionResult* collisions = nullptr);

}  // namespace g2dp
