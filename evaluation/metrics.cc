// Shared ego geometry, option validation, the scenario score and the all-metrics entry point.
#include "evaluation/metrics.h"

#include <cmath>

namespace g2dp {

bool MetricOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!(ttc_step > 0.0) || !(ttc_horizon > ttc_step))
    return fail("ttc_step must be in (0, horizon)");
  if (!(direction_violation >= direction_compliance) || !(direction_compliance > 0.0)) {
    return fail("need 0 < direction_compliance <= direction_violation");
  }
  if (!(direction_horizon > 0.0)) return fail("direction_horizon must be positive");
  if (!(max_overspeed > 0.0)) return fail("max_overspeed must be positive");
  if (!(progress_threshold > 0.0)) return fail("progress_threshold must be positive");
  if (max_drivable_violation < 0.0 || stopped_speed < 0.0 || ttc_stopped_speed < 0.0) {
    return fail("thresholds must be non-negative");
  }
  return true;
}

EgoGeometry ComputeEgoGeometry(const MapIndex& map, const VehicleParameters& vehicle,
                               const std::vector<EgoState>& ego) {
  EgoGeometry geo;
  const size_t n = ego.size();
  geo.centers.reserve(n);
  geo.boxes.reserve(n);
  geo.corners.reserve(n);
  for (const EgoState& e : ego) {
    const OrientedBox box = vehicle.BoxAt(e.pose);
    geo.boxes.push_back(box);
    geo.centers.push_back(box.center);
    geo.corners.push_back(box.Corners());
  }
  geo.center_route = ExtractCenterRoute(map, geo.centers);
  geo.corner_routes = ExtractCornerRoutes(map, geo.corners);
  geo.in_common_lane.resize(n);
  for (size_t i = 0; i < n; ++i) {
    geo.in_common_lane[i] = CornersInCommonOrConnected(map, geo.corner_routes[i]) ? 1 : 0;
  }
  return geo;
}

double ScenarioScore(const MetricScores& s) {
  const double multipliers = s.no_at_fault_collisions * s.drivable_area_compliance *
                             s.making_progress * s.driving_direction_compliance;
  const double weighted = (5.0 * s.progress_along_route + 5.0 * s.ttc_within_bound +
                           4.0 * s.speed_limit_compliance + 2.0 * s.comfort) /
                          16.0;
  return multipliers * weighted;
}

MetricScores EvaluateMetrics(const MetricInput& in, const ExpertRoute& expert,
                             const MetricOptions& options, CollisionResult* collisions_out) {
  MetricScores s;
  if (in.ego.empty()) return s;
  const MapIndex& map = *in.map;
  const EgoGeometry geo = ComputeEgoGeometry(map, in.vehicle, in.ego);
  const CollisionResult collisions = NoAtFaultCollisions(in, geo, options);
  s.no_at_fault_collisions = collisions.score;
  s.collisions = static_cast<int>(collisions.collisions.size());
  s.at_fault_collisions =
      collisions.at_fault_vehicle + collisions.at_fault_vru + collisions.at_fault_object;
  if (collisions_out != nullptr) *collisions_out = collisions;
  s.drivable_area_compliance = DrivableAreaCompliance(map, geo, options);
  const DrivingDirectionResult direction = DrivingDirectionCompliance(map, geo, in.ego, options);
  s.driving_direction_compliance = direction.score;
  s.max_backward = direction.max_backward;
  const ProgressResult progress = ProgressAlongExpertRoute(map, geo, expert, options);
  s.progress_along_route = progress.ratio;
  s.making_progress = progress.making_progress;
  s.ego_progress = progress.ego_progress;
  s.expert_progress = expert.expert_progress;
  const TtcResult ttc = TimeToCollisionWithinBound(in, geo, collisions, options);
  s.ttc_within_bound = ttc.score;
  s.min_ttc = ttc.min_ttc;
  const SpeedLimitResult speed = SpeedLimitCompliance(map, geo, in.ego, options);
  s.speed_limit_compliance = speed.score;
  s.max_overspeed = speed.max_overspeed;
  const ComfortResult comfort = EgoIsComfortable(in.ego, in.vehicle);
  s.comfort = comfort.score;
  s.comfort_violation = comfort.first_violation;
  s.score = ScenarioScore(s);
  return s;
}

}  // namespace g2dp
