// Diffusion Planner's collision energy: the SAT distance conventions, a known value and surrogate
// gradient beside one neighbour, oracle vs predicted futures, and a finite-difference check of the
// raw collision cost inside the surrogate.
#include "guidance/terms/sparse_energy.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/guidance/guidance_test_util.h"

namespace g2dp {
namespace {

OrientedBox Box(double x, double y, double heading, double length, double width) {
  OrientedBox b;
  b.center = Vec2(x, y);
  b.heading = heading;
  b.length = length;
  b.width = width;
  return b;
}

NeighbourFuture Static(const OrientedBox& box, int horizon = 30) {
  NeighbourFuture f;
  f.boxes.assign(horizon + 1, box);
  f.valid.assign(horizon + 1, true);
  return f;
}

EnergyContext ContextWith(std::vector<NeighbourFuture> oracle,
                          std::vector<NeighbourFuture> predicted) {
  EnergyContext ctx;
  ctx.oracle_futures = std::make_shared<const std::vector<NeighbourFuture>>(std::move(oracle));
  ctx.predicted_futures =
      std::make_shared<const std::vector<NeighbourFuture>>(std::move(predicted));
  return ctx;
}

Trajectory AtOrigin(int poses = 31) {
  Trajectory traj;
  traj.dt = 0.1;
  traj.poses.assign(poses, Pose2{});
  return traj;
}

double TapSum(int first, int last) {
  double sum = 0.0;
  for (int j = first; j <= last; ++j) {
    const double s = -2.0 + 0.2 * j;
    sum += std::exp(-s * s / 4.0);
  }
  return sum;
}

TEST(SatDistanceTest, AgreesWithCoreSignedDistanceExceptOnDiagonalSeparation) {
  const OrientedBox a = Box(0, 0, 0.3, 4.0, 2.0);
  for (const OrientedBox& b : {Box(1.0, 0.5, -0.2, 4.0, 2.0), Box(0, 5.0, 0.3, 4.0, 2.0),
                               Box(7.0 * std::cos(0.3), 7.0 * std::sin(0.3), 0.3, 4.0, 2.0)}) {
    EXPECT_NEAR(SatDistance(a, b, false, nullptr), SignedDistance(a, b), 1e-12);
    EXPECT_NEAR(SatDistance(a, b, true, nullptr), SignedDistance(a, b), 1e-12);
  }
  // Axis-aligned boxes apart by 3 m along x and 1 m along y: Diffusion Planner takes the smaller
  // separating gap, core SignedDistance the larger.
  const OrientedBox c = Box(0, 0, 0, 2.0, 2.0), d = Box(5.0, 3.0, 0, 2.0, 2.0);
  EXPECT_NEAR(SatDistance(c, d, false, nullptr), 1.0, 1e-12);
  EXPECT_NEAR(SatDistance(c, d, true, nullptr), 3.0, 1e-12);
  EXPECT_NEAR(SignedDistance(c, d), 3.0, 1e-12);
  Vec2 grad;
  SatDistance(c, d, false, &grad);  // moving c up (towards d) shrinks the y gap
  EXPECT_NEAR(grad.x(), 0.0, 1e-12);
  EXPECT_NEAR(grad.y(), -1.0, 1e-12);
}

TEST(SparseEnergyTest, KnownValueAndLateralSurrogateBesideOneNeighbour) {
  // Ego box: centre (1.67, 0), 6.176 x 3.297 inflated; neighbour 4 x 2 (5 x 3 inflated) to the
  // left with an inflated lateral gap of 0.5 m, so c = 0.5 at each of the 30 future poses.
  const double gap = 0.5;
  const double y_n = gap + (2.297 + 1.0) / 2.0 + (2.0 + 1.0) / 2.0;
  const EnergyContext ctx = ContextWith({}, {Static(Box(1.67, y_n, 0.0, 4.0, 2.0))});
  SparseCollisionEnergy energy(ctx, SparseCollisionEnergy::Options{});
  const Trajectory x = AtOrigin();
  const int n = 30;
  const double e = std::exp(0.5 * n / (n + 1e-5));
  TrajectoryGradient raw;
  EXPECT_NEAR(energy.CollisionCost(x, &raw), e, 1e-12);
  const double g = e / (n + 1e-5);  // d e / d y_k
  EXPECT_NEAR(raw(15, 1), g, 1e-12);
  EXPECT_NEAR(raw(15, 0), 0.0, 1e-12);
  EXPECT_EQ(raw(0, 1), 0.0);

  double value = 0.0;
  TrajectoryGradient grad;
  ASSERT_TRUE(energy.Evaluate(x, &value, &grad));
  EXPECT_NEAR(value, 0.0, 1e-12);                           // <G, p> with every p at the origin
  EXPECT_NEAR(grad(15, 1), 3.0 * g * TapSum(0, 20), 1e-9);  // all 21 taps on future poses
  EXPECT_NEAR(grad(0, 1), 3.0 * g * TapSum(11, 20), 1e-9);  // replicate padding of pose 0
  EXPECT_NEAR(grad(n, 1), 3.0 * g * TapSum(0, 20), 1e-9);   // replicate padding at the end
  for (int k = 0; k <= n; ++k) {
    EXPECT_EQ(grad(k, 0), 0.0) << k;  // lateral only (heading 0: lateral is y)
    EXPECT_EQ(grad(k, 2), 0.0) << k;
    EXPECT_GT(grad(k, 1), 0.0) << k;  // descent moves the ego right, away from the neighbour
  }
}

TEST(SparseEnergyTest, PenetrationAndProximityAreAveragedSeparately) {
  // Two neighbours: one overlapping the ego box by 0.5 m (c = 1.5), one 0.5 m away (c = 0.5).
  const double w_sum = (2.297 + 1.0) / 2.0 + (2.0 + 1.0) / 2.0;
  const EnergyContext ctx = ContextWith({}, {Static(Box(1.67, w_sum - 0.5, 0.0, 4.0, 2.0)),
                                             Static(Box(1.67, -w_sum - 0.5, 0.0, 4.0, 2.0))});
  SparseCollisionEnergy energy(ctx, SparseCollisionEnergy::Options{});
  const int n = 30;
  EXPECT_NEAR(energy.CollisionCost(AtOrigin(), nullptr),
              std::exp(1.5 * n / (n + 1e-5) + 0.5 * n / (n + 1e-5)), 1e-10);
}

TEST(SparseEnergyTest, OracleAndPredictedReadTheirOwnFutures) {
  const double y_n = 0.5 + (2.297 + 1.0) / 2.0 + (2.0 + 1.0) / 2.0;
  const EnergyContext ctx = ContextWith({Static(Box(1.67, y_n, 0.0, 4.0, 2.0))},
                                        {Static(Box(1.67, 40.0, 0.0, 4.0, 2.0))});
  SparseCollisionEnergy::Options oracle, predicted;
  oracle.neighbours = "oracle";
  predicted.neighbours = "predicted";
  TrajectoryGradient g_oracle, g_predicted;
  double value = 0.0;
  ASSERT_TRUE(SparseCollisionEnergy(ctx, oracle).Evaluate(AtOrigin(), &value, &g_oracle));
  ASSERT_TRUE(SparseCollisionEnergy(ctx, predicted).Evaluate(AtOrigin(), &value, &g_predicted));
  EXPECT_GT(g_oracle.norm(), 0.0);
  EXPECT_EQ(g_predicted.norm(), 0.0);  // nobody within clip distance: e = exp(0), no gradient
}

TEST(SparseEnergyTest, RawCollisionCostGradientMatchesFiniteDifferences) {
  int active = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const EnergyContext ctx = testing::MakeCheckContext(seed);
    SparseCollisionEnergy::Options options;
    options.neighbours = seed % 2 ? "oracle" : "predicted";
    SparseCollisionEnergy energy(ctx, options);
    Trajectory x = testing::RandomTrajectory(200 + seed);
    TrajectoryGradient raw;
    energy.CollisionCost(x, &raw);
    if (raw.norm() > 0.0) ++active;
    const double h = 1e-6;
    for (int k = 1; k < x.size(); ++k) {
      for (int c = 0; c < 2; ++c) {
        Trajectory p = x, m = x;
        (c == 0 ? p.poses[k].x : p.poses[k].y) += h;
        (c == 0 ? m.poses[k].x : m.poses[k].y) -= h;
        const double fd =
            (energy.CollisionCost(p, nullptr) - energy.CollisionCost(m, nullptr)) / (2 * h);
        EXPECT_NEAR(raw(k, c), fd, 1e-5 + 1e-4 * std::abs(fd)) << "seed " << seed << " pose " << k;
      }
    }
  }
  EXPECT_GE(active, 4);
}

TEST(SparseEnergyTest, BadOptionsAndMissingFuturesThrow) {
  SparseCollisionEnergy::Options bad;
  bad.neighbours = "telepathy";
  EXPECT_THROW(SparseCollisionEnergy(ContextWith({}, {}), bad), std::invalid_argument);
  EnergyContext empty;
  EXPECT_THROW(SparseCollisionEnergy(empty, SparseCollisionEnergy::Options{}),
               std::invalid_argument);
}

}  // namespace
}  // namespace g2dp
