// Procedural domain randomisation: per-scene draws that widen the generated training distribution
// towards what recorded maps and tracks look like (docs/recorded_data.md, "Why the unguided
// planner fails on TAF-BW": lanes 2.95 / 3.28 / 4.37 m wide at p10 / p50 / p90 against 3.5 m
// everywhere; a centreline point every 4.6 m, p90 17 m, against 1 m; 5 vehicles at the start
// against 27; neighbour positions that jitter). Each scene draws, from its own stream
// DeriveSeed(attempt seed, "domain_randomization"), so that the type builders' draws stay as
// they are:
//
//   lane width     w ~ U[lane_width_min, lane_width_max] for every lane of the layout;
//   traffic        each vehicle that no scripted situation needs is kept with probability
//                  k ~ U[vehicle_keep_min, vehicle_keep_max], before the traffic is simulated;
//   map sampling   with probability map_share, every lane centreline and bound of the stored
//                  map is simplified (Douglas-Peucker at map_tolerance), then split so that no
//                  segment is longer than d ~ U[map_spacing_min, map_spacing_max]; the traffic
//                  drove on the exact geometry, as recorded cars do on a coarsely mapped road;
//   tracking noise every stored agent state gets x, y += N(0, sigma^2) and
//                  heading += N(0, (sigma / 1 m * 0.5 rad)^2), sigma ~ U[0, position_noise_max];
//   close traffic  every vehicle's IDM time headway ~ U[headway_min, headway_max] instead of the
//                  builders' U[1.0, 2.0] s (the imperfect share keeps its 0.6-0.9 s), the
//                  expert's too (instead of U[1.1, 2.0] s; an imperfect expert keeps its own),
//                  and the traffic placed per 100 m of lane scaled by k ~ U[1, density_scale_max]
//                  (recorded drivers follow at a median 1.1-1.4 s, 26-47 % under 1 s;
//                  docs/recorded_data.md, "The route's end"). Drawn from its own stream
//                  DeriveSeed(attempt seed, "domain_randomization_traffic"), so that enabling it
//                  leaves the factors above as they were.
//
// The defaults are the identity, and with them no draw is made: a suite generated without
// randomisation is bit-identical to one generated before it existed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/agent.h"
#include "core/map.h"
#include "scenarios/scene_builder.h"

namespace g2dp {

struct DomainRandomization {
  double lane_width_min = 0.0;  // m; 0: the layout's own width (3.5 m)
  double lane_width_max = 0.0;
  double vehicle_keep_min = 1.0;
  double vehicle_keep_max = 1.0;
  double map_share = 0.0;
  double map_tolerance = 0.05;   // m
  double map_spacing_min = 2.0;  // m
  double map_spacing_max = 20.0;
  double position_noise_max = 0.0;  // m
  double headway_min = 0.0;         // s; both 0: the builders' own headways
  double headway_max = 0.0;
  double density_scale_max = 1.0;  // >= 1; 1: the builders' own traffic density

  template <typename V>
  void Visit(V& v) {
    v("lane_width_min", lane_width_min, "smallest drawn lane width (m, 0 = layout's own)");
    v("lane_width_max", lane_width_max, "largest drawn lane width (m)");
    v("vehicle_keep_min", vehicle_keep_min, "smallest share of unscripted vehicles kept");
    v("vehicle_keep_max", vehicle_keep_max, "largest share of unscripted vehicles kept");
    v("map_share", map_share, "share of scenes whose lane polylines are coarsened");
    v("map_tolerance", map_tolerance, "Douglas-Peucker tolerance of the coarsening (m)");
    v("map_spacing_min", map_spacing_min, "smallest drawn longest segment (m)");
    v("map_spacing_max", map_spacing_max, "largest drawn longest segment (m)");
    v("position_noise_max", position_noise_max, "largest drawn agent position noise sigma (m)");
    v("headway_min", headway_min, "smallest drawn IDM time headway of traffic and expert (s)");
    v("headway_max", headway_max, "largest drawn IDM time headway (s; both 0: the builders')");
    v("density_scale_max", density_scale_max, "largest drawn factor on the placed traffic");
  }
  bool IsValid(std::string* error) const;
  bool enabled() const;
};

// One scene's draws. Identity values (lane_width 0, vehicle_keep 1, map_spacing 0,
// position_noise 0, headways 0, density_scale 1) mean "unchanged".
struct SceneRandomization {
  double lane_width = 0.0;
  double vehicle_keep = 1.0;
  double map_spacing = 0.0;
  double map_tolerance = 0.0;
  double position_noise = 0.0;
  std::uint64_t traffic_seed = 0;  // ThinTraffic's draws
  std::uint64_t noise_seed = 0;    // AddTrackingNoise's draws
  double headway_min = 0.0;        // s; 0: the builders' own headways
  double headway_max = 0.0;
  double expert_headway = 0.0;  // s; 0: the expert style's own
  double density_scale = 1.0;
};

// No draw when `options` is the identity (returns the identity).
SceneRandomization DrawSceneRandomization(const DomainRandomization& options,
                                          std::uint64_t attempt_seed);

// Douglas-Peucker simplification of an open polyline at `tolerance` (m), end points kept, then
// every segment longer than `max_spacing` split into equal parts.
std::vector<Vec2> CoarsenPolyline(const std::vector<Vec2>& points, double tolerance,
                                  double max_spacing);

// CoarsenPolyline on every lane's centreline and bounds.
void CoarsenLanes(Map* map, double tolerance, double max_spacing);

// Keeps each vehicle that no scripted situation needs with probability `keep` (one draw per
// vehicle from `seed`). Always kept: the facts' lead, parked and bay vehicles, stationary vehicles
// and objects, and vehicles with a script (a stop, a slow-down or a cut-in).
void ThinTraffic(std::vector<Actor>* vehicles, const ScenarioFacts& facts, double keep,
                 std::uint64_t seed);

// Gaussian noise on the positions (sigma) and headings (0.5 rad per metre of sigma) of every
// valid state; `seed` drives the draws.
void AddTrackingNoise(std::vector<Agent>* agents, double sigma, std::uint64_t seed);

}  // namespace g2dp
