// Synthetic inputs shared by the guidance tests: cost volumes, a context with a map, a route and
// neighbour futures, and random trajectories.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>

#include "core/trajectory.h"
#include "guidance/energy_context.h"
#include "guidance/energy_registry.h"
#include "guidance/guidance_strategy.h"
#include "occupancy/cost_volume.h"

namespace g2dp::testing {

// 400 x 400 cells at 0.25 m from (-50, -50), `slices` slices at 0.1 s, every cell set to
// field(tau, x, y) at its centre.
std::shared_ptr<CostVolume> MakeVolume(int slices,
                                       const std::function<double(int, double, double)>& field);

// A context for gradient checks: a cost volume that is affine in (x, y) per slice with random
// coefficients (so bilinear interpolation has no kinks), a convex drivable rectangle, a gently
// curved route, speed limit 8 m/s, three vehicles near the ego's path whose oracle and predicted
// futures differ, and two vulnerable road users (a crossing pedestrian, a cyclist ahead in the
// lane) with the same future in both.
EnergyContext MakeCheckContext(std::uint64_t seed);

// Ego-frame trajectory of `poses` poses at 0.1 s: pose 0 at the origin with heading 0, then a
// random speed (4..12 m/s), heading walk and lateral jitter.
Trajectory RandomTrajectory(std::uint64_t seed, int poses = 31);

// A straight trajectory along +x at `speed`, `poses` poses at 0.1 s.
Trajectory StraightTrajectory(double speed, int poses = 31, double y = 0.0);

// The built-in energy terms and guidance strategies, registered once per test process.
struct Registries {
  EnergyRegistry energies{"energy term"};
  GuidanceRegistry strategies{"guidance strategy"};
  Registries();
};
const Registries& Builtins();
inline const EnergyRegistry& Energies() { return Builtins().energies; }

}  // namespace g2dp::testing
