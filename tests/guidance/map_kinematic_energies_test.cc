// Known values of the drivable-area, route, speed-limit and comfort terms.
#include <gtest/gtest.h>

#include <algorithm>

#include "guidance/terms/kinematic_energies.h"
#include "guidance/terms/map_energies.h"
#include "tests/guidance/guidance_test_util.h"

namespace g2dp {
namespace {

EnergyContext StraightRoadContext() {
  EnergyContext ctx;
  auto map = std::make_shared<EgoFrameMap>();
  map->drivable_area.push_back({Vec2(-10, -4), Vec2(100, -4), Vec2(100, 4), Vec2(-10, 4)});
  map->route_centerline = Polyline({Vec2(-10, 0), Vec2(100, 0)});
  ctx.map = map;
  ctx.speed_limit = 8.0;
  return ctx;
}

double ValueOf(const EnergyTerm& term, const Trajectory& x) {
  double value = -1.0;
  EXPECT_TRUE(term.Evaluate(x, &value, nullptr));
  return value;
}

TEST(DrivableAreaEnergyTest, ZeroInsideSquaredDistanceOfCornersOutside) {
  const EnergyContext ctx = StraightRoadContext();
  DrivableAreaEnergy energy(ctx, DrivableAreaEnergy::Options{});
  EXPECT_DOUBLE_EQ(ValueOf(energy, testing::StraightTrajectory(5.0)), 0.0);
  // At y = 3.5 the left corners are at 3.5 + 1.1485, i.e. 0.6485 m beyond the edge at y = 4.
  const double out = 3.5 + 2.297 / 2.0 - 4.0;
  const int future = 30;
  EXPECT_NEAR(ValueOf(energy, testing::StraightTrajectory(5.0, 31, 3.5)), future * 2 * out * out,
              1e-9);
  DrivableAreaEnergy::Options inflated;
  inflated.inflation = 0.2;
  EXPECT_NEAR(ValueOf(DrivableAreaEnergy(ctx, inflated), testing::StraightTrajectory(5.0, 31, 3.5)),
              future * 2 * (out + 0.2) * (out + 0.2), 1e-9);
  EXPECT_THROW(DrivableAreaEnergy(EnergyContext{}, DrivableAreaEnergy::Options{}),
               std::invalid_argument);
}

TEST(DrivableAreaEnergyTest, NearestPolygonWinsWhateverItsPlaceInTheList) {
  // Polygons are culled by their bounding boxes: the answer must not depend on their order.
  const Polygon far = {Vec2(50, 50), Vec2(60, 50), Vec2(60, 60), Vec2(50, 60)};
  const Polygon near = {Vec2(0, 0), Vec2(10, 0), Vec2(10, 4), Vec2(0, 4)};
  const Polygon tilted = {Vec2(20, -10), Vec2(30, -5), Vec2(28, 0), Vec2(18, -5)};
  const Vec2 point(5.0, 7.0);  // 3 m above `near`
  for (int order = 0; order < 3; ++order) {
    EnergyContext ctx;
    auto map = std::make_shared<EgoFrameMap>();
    std::vector<Polygon> polygons = {far, tilted, near};
    std::rotate(polygons.begin(), polygons.begin() + order, polygons.end());
    map->drivable_area = polygons;
    ctx.map = map;
    DrivableAreaEnergy energy(ctx, DrivableAreaEnergy::Options{});
    Vec2 closest;
    EXPECT_NEAR(energy.DistanceOutside(point, &closest), 3.0, 1e-12) << "order " << order;
    EXPECT_NEAR((closest - Vec2(5.0, 4.0)).norm(), 0.0, 1e-12);
    EXPECT_EQ(energy.DistanceOutside(Vec2(24.0, -5.0), &closest), 0.0);  // inside `tilted`
    EXPECT_EQ(closest, Vec2(24.0, -5.0));
  }
}

TEST(RouteEnergyTest, SquaredLateralOffsetBeyondTheDeadband) {
  const EnergyContext ctx = StraightRoadContext();
  const Trajectory x = testing::StraightTrajectory(5.0, 31, 2.0);
  EXPECT_NEAR(ValueOf(RouteEnergy(ctx, RouteEnergy::Options{}), x), 30 * 4.0, 1e-9);
  RouteEnergy::Options band;
  band.deadband = 0.5;
  RouteEnergy energy(ctx, band);
  EXPECT_NEAR(ValueOf(energy, x), 30 * 1.5 * 1.5, 1e-9);
  TrajectoryGradient grad;
  double value = 0.0;
  ASSERT_TRUE(energy.Evaluate(x, &value, &grad));
  EXPECT_NEAR(grad(5, 1), 2.0 * 1.5, 1e-9);
  EXPECT_NEAR(grad(5, 0), 0.0, 1e-9);
}

TEST(SpeedLimitEnergyTest, HingeOnSpeedOverTheLimit) {
  const EnergyContext ctx = StraightRoadContext();
  SpeedLimitEnergy energy(ctx, SpeedLimitEnergy::Options{});
  EXPECT_DOUBLE_EQ(energy.limit(), 8.0);
  EXPECT_NEAR(ValueOf(energy, testing::StraightTrajectory(10.0)), 30 * 4.0, 1e-9);
  EXPECT_DOUBLE_EQ(ValueOf(energy, testing::StraightTrajectory(7.0)), 0.0);
  SpeedLimitEnergy::Options own;
  own.limit = 12.0;
  own.margin = 1.0;
  EXPECT_DOUBLE_EQ(SpeedLimitEnergy(ctx, own).limit(), 13.0);
  // No limit known anywhere: no penalty.
  EXPECT_DOUBLE_EQ(ValueOf(SpeedLimitEnergy(EnergyContext{}, SpeedLimitEnergy::Options{}),
                           testing::StraightTrajectory(30.0)),
                   0.0);
}

TEST(ComfortEnergyTest, ZeroAtConstantVelocityKnownAtConstantAcceleration) {
  ComfortEnergy energy(ComfortEnergy::Options{});
  EXPECT_NEAR(ValueOf(energy, testing::StraightTrajectory(10.0)), 0.0, 1e-9);
  Trajectory accel;
  accel.dt = 0.1;
  const double a = 2.0;
  for (int k = 0; k <= 30; ++k) {
    const double t = k * accel.dt;
    accel.poses.push_back(Pose2{0.5 * a * t * t, 0.0, 0.0});
  }
  // 29 interior accelerations of exactly a, jerk 0: E = dt * 1.0 * 29 * a^2.
  EXPECT_NEAR(ValueOf(energy, accel), 0.1 * 29 * a * a, 1e-6);
  ComfortEnergy::Options bad;
  bad.jerk_weight = -1.0;
  EXPECT_THROW(ComfortEnergy{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace g2dp
