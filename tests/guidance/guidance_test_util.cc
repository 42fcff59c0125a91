#include "tests/guidance/guidance_test_util.h"

#include <cmath>
#include <random>

namespace g2dp::testing {

std::shared_ptr<CostVolume> MakeVolume(int slices,
                                       const std::function<double(int, double, double)>& field) {
  GridSpec spec;
  spec.size_x = 400;
  spec.size_y = 400;
  spec.resolution = 0.25;
  spec.origin_x = -50.0;
  spec.origin_y = -50.0;
  auto volume = std::make_shared<CostVolume>(spec, slices, 0.1);
  for (int tau = 1; tau <= slices; ++tau) {
    float* data = volume->slice(tau);
    for (int j = 0; j < spec.size_y; ++j) {
      for (int i = 0; i < spec.size_x; ++i) {
        data[j * spec.size_x + i] =
            static_cast<float>(field(tau, spec.CellCenterX(i), spec.CellCenterY(j)));
      }
    }
  }
  return volume;
}

namespace {

NeighbourFuture MovingBox(int id, Vec2 start, Vec2 velocity, double heading, int horizon,
                          AgentType type = AgentType::kVehicle, double length = 4.5,
                          double width = 1.9) {
  NeighbourFuture future;
  future.id = id;
  future.type = type;
  for (int tau = 0; tau <= horizon; ++tau) {
    OrientedBox box;
    box.center = start + velocity * (0.1 * tau);
    box.heading = heading;
    box.length = length;
    box.width = width;
    future.boxes.push_back(box);
    future.valid.push_back(true);
  }
  return future;
}

}  // namespace

EnergyContext MakeCheckContext(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> coef(-0.02, 0.02);
  std::vector<double> a(31), b(31), c(31);
  for (int tau = 0; tau < 31; ++tau) {
    a[tau] = 0.5 + coef(rng);
    b[tau] = coef(rng) * 0.3;
    c[tau] = coef(rng);
  }
  EnergyContext ctx;
  ctx.dt = 0.1;
  ctx.horizon = 30;
  ctx.speed_limit = 8.0;
  ctx.cost_volume =
      MakeVolume(30, [&](int tau, double x, double y) { return a[tau] + b[tau] * x + c[tau] * y; });
  auto map = std::make_shared<EgoFrameMap>();
  map->drivable_area.push_back({Vec2(-10, -3), Vec2(60, -3), Vec2(60, 3.5), Vec2(-10, 3.5)});
  std::vector<Vec2> route;
  for (int i = 0; i <= 60; ++i) {
    const double s = -10.0 + i * 2.0;
    route.emplace_back(s, 0.3 + 0.002 * s * s);
  }
  map->route_centerline = Polyline(route);
  ctx.map = map;
  std::vector<NeighbourFuture> oracle, predicted;
  oracle.push_back(MovingBox(1, Vec2(12, 2.6), Vec2(2.0, 0.0), 0.0, 30));
  oracle.push_back(MovingBox(2, Vec2(25, -2.4), Vec2(-3.0, 0.2), kPi, 30));
  oracle.push_back(MovingBox(3, Vec2(6, -3.0), Vec2(5.0, 0.5), 0.1, 30));
  predicted.push_back(MovingBox(1, Vec2(12, 2.6), Vec2(1.0, 0.0), 0.0, 30));
  predicted.push_back(MovingBox(2, Vec2(25, -2.4), Vec2(-3.0, 0.0), kPi, 30));
  predicted.push_back(MovingBox(3, Vec2(6, -3.0), Vec2(6.0, 0.0), 0.1, 30));
  // Vulnerable road users near the path: a pedestrian crossing ahead, a cyclist in the lane.
  for (auto* futures : {&oracle, &predicted}) {
    futures->push_back(MovingBox(4, Vec2(16, -3.5), Vec2(0.0, 1.3), kPi / 2, 30,
                                 AgentType::kPedestrian, 0.6, 0.6));
    futures->push_back(
        MovingBox(5, Vec2(7, 1.2), Vec2(3.5, 0.0), 0.0, 30, AgentType::kBicycle, 1.8, 0.7));
  }
  ctx.oracle_futures = std::make_shared<const std::vector<NeighbourFuture>>(oracle);
  ctx.predicted_futures = std::make_shared<const std::vector<NeighbourFuture>>(predicted);
  return ctx;
}

Trajectory RandomTrajectory(std::uint64_t seed, int poses) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> speed_dist(4.0, 12.0), unit(-1.0, 1.0);
  Trajectory traj;
  traj.dt = 0.1;
  traj.poses.resize(poses);
  const double speed = speed_dist(rng);
  double heading = 0.0, yaw_rate = 0.2 * unit(rng);
  for (int k = 1; k < poses; ++k) {
    yaw_rate += 0.1 * unit(rng);
    heading += yaw_rate * traj.dt;
    const Pose2& prev = traj.poses[k - 1];
    const double v = speed * (1.0 + 0.1 * unit(rng));
    traj.poses[k].x = prev.x + v * traj.dt * std::cos(heading);
    traj.poses[k].y = prev.y + v * traj.dt * std::sin(heading) + 0.05 * unit(rng);
    traj.poses[k].heading = heading + 0.05 * unit(rng);
  }
  return traj;
}

Trajectory StraightTrajectory(double speed, int poses, double y) {
  Trajectory traj;
  traj.dt = 0.1;
  traj.poses.resize(poses);
  for (int k = 0; k < poses; ++k) {
    traj.poses[k].x = speed * traj.dt * k;
    traj.poses[k].y = k == 0 ? 0.0 : y;
  }
  return traj;
}

Registries::Registries() {
  RegisterBuiltinEnergies(energies);
  RegisterBuiltinStrategies(strategies);
}

const Registries& Builtins() {
  static const Registries* registries = new Registries();
  return *registries;
}

}  // namespace g2dp::testing
