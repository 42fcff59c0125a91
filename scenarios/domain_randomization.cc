// Procedural domain randomisation (see domain_randomization.h).
#include "scenarios/domain_randomization.h"

#include <algorithm>
#include <cmath>

#include "core/rng.h"
#include "scenarios/sampling.h"

namespace g2dp {
namespace {

bool InRange(double x, double lo, double hi) { return std::isfinite(x) && x >= lo && x <= hi; }

// Distance from p to the segment [a, b].
double SegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// Marks the points that Douglas-Peucker keeps between first and last (both kept already).
void MarkKept(const std::vector<Vec2>& points, int first, int last, double tolerance,
              std::vector<bool>* keep) {
  double worst = -1.0;
  int index = -1;
  for (int i = first + 1; i < last; ++i) {
    const double d = SegmentDistance(points[i], points[first], points[last]);
    if (d > worst) {
      worst = d;
      index = i;
    }
  }
  if (index < 0 || worst <= tolerance) return;
  (*keep)[index] = true;
  MarkKept(points, first, index, tolerance, keep);
  MarkKept(points, index, last, tolerance, keep);
}

}  // namespace

bool DomainRandomization::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = "domain randomization: " + m;
    return false;
  };
  const bool width = lane_width_min > 0.0 || lane_width_max > 0.0;
  if (width &&
      !(InRange(lane_width_min, 2.5, 5.0) && InRange(lane_width_max, lane_width_min, 5.0))) {
    return fail("lane_width_min <= lane_width_max must lie in [2.5, 5] m (or both 0)");
  }
  if (!InRange(vehicle_keep_min, 0.0, 1.0) || !InRange(vehicle_keep_max, vehicle_keep_min, 1.0)) {
    return fail("vehicle_keep_min <= vehicle_keep_max must lie in [0, 1]");
  }
  if (!InRange(map_share, 0.0, 1.0)) return fail("map_share must lie in [0, 1]");
  if (!InRange(map_tolerance, 0.0, 1.0)) return fail("map_tolerance must lie in [0, 1] m");
  if (!InRange(map_spacing_min, 0.5, 100.0) || !InRange(map_spacing_max, map_spacing_min, 100.0)) {
    return fail("map_spacing_min <= map_spacing_max must lie in [0.5, 100] m");
  }
  if (!InRange(position_noise_max, 0.0, 1.0))
    return fail("position_noise_max must lie in [0, 1] m");
  const bool headway = headway_min > 0.0 || headway_max > 0.0;
  if (headway && !(InRange(headway_min, 0.3, 3.0) && InRange(headway_max, headway_min, 3.0))) {
    return fail("headway_min <= headway_max must lie in [0.3, 3] s (or both 0)");
  }
  if (!InRange(density_scale_max, 1.0, 4.0)) return fail("density_scale_max must lie in [1, 4]");
  return true;
}

bool DomainRandomization::enabled() const {
  return lane_width_max > 0.0 || vehicle_keep_min < 1.0 || map_share > 0.0 ||
         position_noise_max > 0.0 || headway_max > 0.0 || density_scale_max > 1.0;
}

SceneRandomization DrawSceneRandomization(const DomainRandomization& o,
                                          std::uint64_t attempt_seed) {
  SceneRandomization r;
  if (!o.enabled()) return r;
  Sampler rng(DeriveSeed(attempt_seed, "domain_randomization"));
  // Every draw is made whatever the options, so one factor's range never shifts another's draw.
  const double width = rng.Uniform(o.lane_width_min, o.lane_width_max);
  const double keep = rng.Uniform(o.vehicle_keep_min, o.vehicle_keep_max);
  const bool coarsen = rng.Bernoulli(o.map_share);
  const double spacing = rng.Uniform(o.map_spacing_min, o.map_spacing_max);
  const double noise = rng.Uniform(0.0, o.position_noise_max);
  r.traffic_seed = rng.Next();
  r.noise_seed = rng.Next();
  if (o.lane_width_max > 0.0) r.lane_width = width;
  r.vehicle_keep = keep;
  if (coarsen) {
    r.map_spacing = spacing;
    r.map_tolerance = o.map_tolerance;
  }
  r.position_noise = noise;
  if (o.headway_max > 0.0 || o.density_scale_max > 1.0) {
    Sampler traffic(DeriveSeed(attempt_seed, "domain_randomization_traffic"));
    const double expert_headway = traffic.Uniform(o.headway_min, o.headway_max);
    const double density = traffic.Uniform(1.0, o.density_scale_max);
    if (o.headway_max > 0.0) {
      r.headway_min = o.headway_min;
      r.headway_max = o.headway_max;
      r.expert_headway = expert_headway;
    }
    r.density_scale = density;
  }
  return r;
}

std::vector<Vec2> CoarsenPolyline(const std::vector<Vec2>& points, double tolerance,
                                  double max_spacing) {
  const int n = static_cast<int>(points.size());
  if (n < 2) return points;
  std::vector<bool> keep(n, false);
  keep[0] = keep[n - 1] = true;
  MarkKept(points, 0, n - 1, tolerance, &keep);
  std::vector<Vec2> out{points[0]};
  for (int i = 1; i < n; ++i) {
    if (!keep[i]) continue;
    const Vec2 a = out.back();
    const Vec2 b = points[i];
    const int parts = std::max(1, static_cast<int>(std::ceil((b - a).norm() / max_spacing)));
    for (int k = 1; k <= parts; ++k) out.push_back(a + (b - a) * (static_cast<double>(k) / parts));
  }
  return out;
}

void CoarsenLanes(Map* map, double tolerance, double max_spacing) {
  for (Lane& lane : map->lanes) {
    lane.centerline = Polyline(CoarsenPolyline(lane.centerline.points(), tolerance, max_spacing));
    lane.left_boundary = CoarsenPolyline(lane.left_boundary, tolerance, max_spacing);
    lane.right_boundary = CoarsenPolyline(lane.right_boundary, tolerance, max_spacing);
  }
}

void ThinTraffic(std::vector<Actor>* vehicles, const ScenarioFacts& facts, double keep,
                 std::uint64_t seed) {
  if (keep >= 1.0) return;
  Sampler rng(seed);
  auto needed = [&](const Actor& a) {
    const auto& bay = facts.bay_vehicle_ids;
    return a.id == facts.lead_id || a.id == facts.parked_id ||
           std::count(bay.begin(), bay.end(), a.id) > 0 || a.stationary ||
           std::isfinite(a.stop_time) || std::isfinite(a.slow_time) || std::isfinite(a.cut_in_time);
  };
  std::vector<Actor> kept;
  for (Actor& a : *vehicles) {
    const bool draw = rng.Bernoulli(keep);  // drawn for every vehicle: stable across facts
    if (needed(a) || draw) kept.push_back(std::move(a));
  }
  *vehicles = std::move(kept);
}

void AddTrackingNoise(std::vector<Agent>* agents, double sigma, std::uint64_t seed) {
  if (sigma <= 0.0) return;
  Sampler rng(seed);
  const double heading_sigma = 0.5 * sigma;  // rad per metre of sigma
  for (Agent& agent : *agents) {
    for (AgentState& s : agent.states) {
      if (!s.valid) continue;
      s.x += rng.Normal(0.0, sigma);
      s.y += rng.Normal(0.0, sigma);
      s.heading = WrapAngle(s.heading + rng.Normal(0.0, heading_sigma));
    }
  }
}

}  // namespace g2dp
