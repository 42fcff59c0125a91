// no_ego_at_fault_collisions (2.1) and time_to_collision_within_bound (2.6).
#include <algorithm>
#include <cmath>
#include <limits>

#include "evaluation/metrics.h"

namespace g2dp {
namespace {

constexpr double kAheadAngle = kPi / 6.0;         // 30 deg
constexpr double kBehindAngle = 5.0 * kPi / 6.0;  // 150 deg

// Angle between the ego heading and the vector from the rear axle to `target`, in [0, pi].
double BearingAngle(const Pose2& rear_axle, const Vec2& target) {
  const Vec2 rel = target - rear_axle.position();
  const Vec2 forward(std::cos(rear_axle.heading), std::sin(rear_axle.heading));
  return std::abs(std::atan2(forward.x() * rel.y() - forward.y() * rel.x(), forward.dot(rel)));
}

// Circle pre-check, then the exact rectangle test (touching counts).
bool BoxesCollide(const OrientedBox& a, const OrientedBox& b) {
  const double reach = 0.5 * (std::hypot(a.width, a.length) + std::hypot(b.width, b.length));
  if ((a.center - b.center).squaredNorm() >= reach * reach) return false;
  return Intersects(a, b);
}

bool SegmentHitsBox(const Vec2& a, const Vec2& b, const OrientedBox& box) {
  const std::array<Vec2, 4> c = box.Corners();
  const Polygon polygon(c.begin(), c.end());
  if (Contains(polygon, a) || Contains(polygon, b)) return true;
  for (int k = 0; k < 4; ++k) {
    if (SegmentsIntersect(a, b, c[k], c[(k + 1) % 4])) return true;
  }
  return false;
}

bool IsAgent(AgentType type) { return type != AgentType::kStaticObject; }

CollisionType Classify(const EgoState& ego, const OrientedBox& ego_box, const TrackedObject& track,
                       const MetricOptions& options) {
  if (ego.speed() <= options.stopped_speed) return CollisionType::kStoppedEgo;
  if (!IsAgent(track.type) || track.speed() <= options.stopped_speed) {
    return CollisionType::kStoppedTrack;
  }
  if (BearingAngle(ego.pose, track.box.center) > kBehindAngle) return CollisionType::kActiveRear;
  const std::array<Vec2, 4> corners = ego_box.Corners();
  if (SegmentHitsBox(corners[0], corners[3], track.box)) return CollisionType::kActiveFront;
  return CollisionType::kActiveLateral;
}

}  // namespace

const char* CollisionTypeToString(CollisionType type) {
  static const char* const kNames[] = {"stopped_ego", "stopped_track", "active_front",
                                       "active_rear", "active_lateral"};
  return kNames[static_cast<int>(type)];
}

CollisionResult NoAtFaultCollisions(const MetricInput& in, const EgoGeometry& geo,
                                    const MetricOptions& options) {
  CollisionResult result;
  const size_t n = in.ego.size();
  result.at_fault_step.assign(n, 0);
  std::vector<int> collided;
  for (size_t i = 0; i < n && i < in.objects.size(); ++i) {
    const EgoState& ego = in.ego[i];
    for (const TrackedObject& track : in.objects[i]) {
      if (std::find(collided.begin(), collided.end(), track.id) != collided.end()) continue;
      if (!BoxesCollide(geo.boxes[i], track.box)) continue;
      collided.push_back(track.id);
      Collision c;
      c.step = static_cast<int>(i);
      c.track_id = track.id;
      c.track_type = track.type;
      c.type = Classify(ego, geo.boxes[i], track, options);
      c.at_fault = c.type == CollisionType::kActiveFront ||
                   c.type == CollisionType::kStoppedTrack ||
                   (c.type == CollisionType::kActiveLateral && !geo.in_common_lane[i]);
      const double ve = ego.speed();
      const double va = track.speed();
      const double dtheta = ego.pose.heading - track.box.heading;
      c.energy =
          0.5 * std::sqrt(std::max(0.0, ve * ve + va * va - 2.0 * ve * va * std::cos(dtheta)));
      if (c.at_fault) {
        result.at_fault_step[i] = 1;
        if (IsVulnerable(track.type)) {
          ++result.at_fault_vru;
        } else if (track.type == AgentType::kVehicle) {
          ++result.at_fault_vehicle;
        } else {
          ++result.at_fault_object;
        }
      }
      result.collisions.push_back(c);
    }
  }
  if (result.at_fault_vru + result.at_fault_vehicle + result.at_fault_object > 0) {
    // Thresholds VRU 0, vehicle 0, object 1: prod max(0, 1 - n / (thr + 1)).
    result.score = std::max(0.0, 1.0 - result.at_fault_vru / 1.0) *
                   std::max(0.0, 1.0 - result.at_fault_vehicle / 1.0) *
                   std::max(0.0, 1.0 - result.at_fault_object / 2.0);
  }
  return result;
}

namespace {

struct Moving {
  OrientedBox box;
  Vec2 step;  // displacement per projection step
};

OrientedBox Elongated(const Moving& m, double horizon_steps) {
  OrientedBox box = m.box;
  box.center += 0.5 * horizon_steps * m.step;
  box.length += m.step.norm() * horizon_steps;
  return box;
}

}  // namespace

TtcResult TimeToCollisionWithinBound(const MetricInput& in, const EgoGeometry& geo,
                                     const CollisionResult& collisions,
                                     const MetricOptions& options) {
  TtcResult result;
  const double inf = std::numeric_limits<double>::infinity();
  const size_t n = in.ego.size();
  result.ttc.assign(n, inf);
  result.min_ttc = inf;
  // np.arange(step, horizon, step): ceil((horizon - step) / step) projection steps.
  const int steps =
      static_cast<int>(std::ceil((options.ttc_horizon - options.ttc_step) / options.ttc_step));
  const double horizon_steps = options.ttc_horizon / options.ttc_step;
  std::vector<int> excluded;
  std::vector<Moving> relevant;
  for (size_t i = 0; i < n && i < in.objects.size(); ++i) {
    for (const Collision& c : collisions.collisions) {
      if (c.step == static_cast<int>(i)) excluded.push_back(c.track_id);
    }
    const EgoState& ego = in.ego[i];
    const bool loose = !geo.in_common_lane[i] || in.map->InIntersection(ego.pose.position());
    Moving ego_moving{geo.boxes[i], Vec2::Zero()};
    const double v = ego.speed();
    ego_moving.step =
        Vec2(std::cos(geo.boxes[i].heading), std::sin(geo.boxes[i].heading)) * v * options.ttc_step;
    const OrientedBox ego_long = Elongated(ego_moving, horizon_steps);
    relevant.clear();
    bool any_candidate = false;
    for (const TrackedObject& track : in.objects[i]) {
      if (std::find(excluded.begin(), excluded.end(), track.id) != excluded.end()) continue;
      const double angle = BearingAngle(ego.pose, track.box.center);
      if (!(angle < kAheadAngle || (loose && !(angle > kBehindAngle)))) continue;
      any_candidate = true;
      const double speed = track.type == AgentType::kStaticObject ? 0.0 : track.speed();
      Moving m{track.box, Vec2(std::cos(track.box.heading), std::sin(track.box.heading)) * speed *
                              options.ttc_step};
      if (BoxesCollide(ego_long, Elongated(m, horizon_steps))) relevant.push_back(m);
    }
    if (collisions.at_fault_step[i]) {
      result.ttc[i] = 0.0;
    } else if (any_candidate && v > options.ttc_stopped_speed) {
      for (int k = 0; k < steps && result.ttc[i] == inf; ++k) {
        OrientedBox ego_box = ego_moving.box;
        ego_box.center += (k + 1) * ego_moving.step;
        for (const Moving& m : relevant) {
          OrientedBox box = m.box;
          box.center += (k + 1) * m.step;
          if (BoxesCollide(ego_box, box)) {
            result.ttc[i] = options.ttc_step + k * options.ttc_step;
            break;
          }
        }
      }
    }
    result.min_ttc = std::min(result.min_ttc, result.ttc[i]);
    if (!(result.ttc[i] > options.least_min_ttc)) result.score = 0.0;
  }
  return result;
}

}  // namespace g2dp
