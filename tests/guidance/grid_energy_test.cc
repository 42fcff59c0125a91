// Grid energy: lattice size, known values for topk / mean / max on a cost volume with one hot
// square, the outside-the-grid convention, the top-K gradient on a known slope, and the fast
// path against the plain point-by-point evaluation (grid_energy_reference.h).
#include "guidance/terms/grid_energy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "occupancy/occupancy_margin.h"
#include "tests/guidance/grid_energy_reference.h"
#include "tests/guidance/guidance_test_util.h"

namespace g2dp {
namespace {

// A 5 m x 2 m vehicle with the rear axle 1 m from its back: at 0.25 m the 20 x 8 lattice points
// of a pose at the origin with heading 0 lie exactly on cell centres (x = -0.875 + 0.25 a).
VehicleParameters SquareVehicle() {
  VehicleParameters v;
  v.front_length = 4.0;
  v.rear_length = 1.0;
  v.width = 2.0;
  return v;
}

// Hot (1) cells: centres x in [2.1, 4.2], y in [-0.9, 0.9], i.e. the lattice columns
// x = 2.125 .. 3.875 (8 of 20) in all 8 rows: 64 of 160 points.
std::shared_ptr<CostVolume> HotSquare() {
  return testing::MakeVolume(30, [](int, double x, double y) {
    return (x > 2.1 && x < 4.2 && y > -0.9 && y < 0.9) ? 1.0 : 0.0;
  });
}

Trajectory Stationary(int poses, double x = 0.0, double y = 0.0) {
  Trajectory traj;
  traj.dt = 0.1;
  traj.poses.assign(poses, Pose2{x, y, 0.0});
  traj.poses[0] = Pose2{};
  return traj;
}

double EnergyOf(const GridEnergy::Options& options, const Trajectory& traj) {
  GridEnergy energy(HotSquare(), SquareVehicle(), options);
  double value = -1.0;
  EXPECT_TRUE(energy.Evaluate(traj, &value, nullptr));
  return value;
}

TEST(GridEnergyTest, PacificaLatticeHas189PointsAtQuarterMetre) {
  GridEnergy energy(HotSquare(), VehicleParameters{}, GridEnergy::Options{});
  EXPECT_EQ(energy.lattice().size(), 189u);  // 21 x 9 for 5.176 m x 2.297 m
  GridEnergy::Options coarse;
  coarse.lattice_spacing = 0.5;
  EXPECT_EQ(GridEnergy(HotSquare(), VehicleParameters{}, coarse).lattice().size(), 50u);  // 10 x 5
}

TEST(GridEnergyTest, KnownValuesForTopKMeanAndMax) {
  GridEnergy::Options options;
  const Trajectory traj = Stationary(3);  // poses 1 and 2 cost, pose 0 does not
  options.aggregation = "topk";
  options.k = 15;
  EXPECT_DOUBLE_EQ(EnergyOf(options, traj), 2.0);  // 15 of 64 hot points: mean 1 per pose
  options.k = 100;
  EXPECT_NEAR(EnergyOf(options, traj), 2.0 * 64.0 / 100.0, 1e-12);
  options.aggregation = "mean";
  EXPECT_NEAR(EnergyOf(options, traj), 2.0 * 64.0 / 160.0, 1e-12);
  options.aggregation = "max";
  EXPECT_DOUBLE_EQ(EnergyOf(options, traj), 2.0);
  // Far from the square every sample is 0.
  EXPECT_DOUBLE_EQ(EnergyOf(options, Stationary(3, -20.0, 10.0)), 0.0);
}

TEST(GridEnergyTest, PoseCostsAndOutsideTheGridCostOne) {
  GridEnergy energy(HotSquare(), SquareVehicle(), GridEnergy::Options{});
  Trajectory traj = Stationary(4);
  traj.poses[3] = Pose2{200.0, 0.0, 0.0};  // outside the 100 m x 100 m grid: unknown, cost 1
  double value = 0.0;
  TrajectoryGradient grad;
  ASSERT_TRUE(energy.Evaluate(traj, &value, &grad));
  ASSERT_EQ(energy.last_pose_costs().size(), 4u);
  EXPECT_DOUBLE_EQ(energy.last_pose_costs()[0], 0.0);
  EXPECT_DOUBLE_EQ(energy.last_pose_costs()[1], 1.0);
  EXPECT_DOUBLE_EQ(energy.last_pose_costs()[3], 1.0);
  EXPECT_DOUBLE_EQ(value, 3.0);
  EXPECT_EQ(grad.row(3).norm(), 0.0);
  EXPECT_EQ(grad.row(0).norm(), 0.0);
}

TEST(GridEnergyTest, GradientOfASlopeIsItsTopKMean) {
  // psi = 0.1 x + 0.05 y: every sample has gradient (0.1, 0.05), so dE/d(x, y) per pose is that.
  auto volume = testing::MakeVolume(30, [](int, double x, double y) { return 0.1 * x + 0.05 * y; });
  GridEnergy energy(volume, VehicleParameters{}, GridEnergy::Options{});
  Trajectory traj = testing::RandomTrajectory(4);
  double value = 0.0;
  TrajectoryGradient grad;
  ASSERT_TRUE(energy.Evaluate(traj, &value, &grad));
  for (int k = 1; k < traj.size(); ++k) {
    EXPECT_NEAR(grad(k, 0), 0.1, 1e-4) << k;
    EXPECT_NEAR(grad(k, 1), 0.05, 1e-4) << k;
  }
  const GradientCheckResult check = CheckEnergyGradient(energy, traj, 1e-6, 1e-5, 1e-4);
  EXPECT_TRUE(check.ok) << check.message;
}

// A rough field (hashed noise over a slope, no ties) and trajectories inside the grid, across
// its border and outside it, at dt = slice_dt and at dt = slice_dt / 2 (blended slices).
TEST(GridEnergyTest, FastPathEqualsReferenceInsideAcrossAndOutsideTheGrid) {
  auto volume = testing::MakeVolume(30, [](int tau, double x, double y) {
    const double h = std::sin(12.9898 * x + 78.233 * y + 0.37 * tau) * 43758.5453;
    return 0.3 * (h - std::floor(h)) + 0.004 * x + 0.002 * tau;
  });
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> heading(-3.0, 3.0);
  int checked = 0;
  for (const char* aggregation : {"topk", "mean", "max"}) {
    GridEnergy::Options options;
    options.aggregation = aggregation;
    GridEnergy energy(volume, VehicleParameters{}, options);
    for (int trial = 0; trial < 12; ++trial) {
      Trajectory x = testing::RandomTrajectory(30 + trial);
      const double shift = trial % 3 == 0 ? 0.0 : (trial % 3 == 1 ? 46.0 : 60.0);
      const double turn = heading(rng);
      for (Pose2& pose : x.poses) {
        pose = Pose2{pose.x * std::cos(turn) - pose.y * std::sin(turn) + shift,
                     pose.x * std::sin(turn) + pose.y * std::cos(turn), pose.heading + turn};
      }
      x.dt = trial % 2 == 0 ? 0.1 : 0.05;
      double fast = 0.0, reference = 0.0;
      TrajectoryGradient fast_grad, reference_grad;
      std::vector<double> reference_costs;
      ASSERT_TRUE(energy.Evaluate(x, &fast, &fast_grad));
      ASSERT_TRUE(EvaluateGridEnergyReference(*volume, energy.lattice(), energy.aggregation(),
                                              energy.selected_points(), x, &reference,
                                              &reference_grad, &reference_costs));
      EXPECT_NEAR(fast, reference, 1e-10) << aggregation << " trial " << trial;
      for (int k = 0; k < x.size(); ++k) {
        EXPECT_NEAR(energy.last_pose_costs()[k], reference_costs[k], 1e-12) << k;
        for (int c = 0; c < 3; ++c) {
          EXPECT_NEAR(fast_grad(k, c), reference_grad(k, c), 1e-9)
              << aggregation << " trial " << trial << " pose " << k << " component " << c;
        }
      }
      double value_only = 0.0;
      ASSERT_TRUE(energy.Evaluate(x, &value_only, nullptr));
      EXPECT_EQ(value_only, fast);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 36);
}

TEST(GridEnergyTest, BadOptionsAndMissingVolumeThrow) {
  GridEnergy::Options bad;
  bad.aggregation = "median";
  EXPECT_THROW(GridEnergy(HotSquare(), SquareVehicle(), bad), std::invalid_argument);
  bad.aggregation = "topk";
  bad.k = 0;
  EXPECT_THROW(GridEnergy(HotSquare(), SquareVehicle(), bad), std::invalid_argument);
  EXPECT_THROW(GridEnergy(nullptr, SquareVehicle(), GridEnergy::Options{}), std::invalid_argument);
  EXPECT_EQ(StringToFootprintAggregation("max"), FootprintAggregation::kMax);
}

TEST(GridEnergyTest, NonFiniteTrajectoryFails) {
  GridEnergy energy(HotSquare(), SquareVehicle(), GridEnergy::Options{});
  Trajectory traj = Stationary(3);
  traj.poses[2].heading = std::nan("");
  double value = 0.0;
  EXPECT_FALSE(energy.Evaluate(traj, &value, nullptr));
}

// A reused prediction (CostVolume::Reframed): GridEnergy reads the pose moved into the data's
// frame and rotates the gradient back. Its value and gradient equal the plain evaluation through
// the reframed CostVolume::Query (an independent path), its gradient matches central differences
// on a curved field (mean aggregation: no top-K switching), and the frame matters.
TEST(GridEnergyTest, ReframedVolumeEqualsReferenceAndFiniteDifferences) {
  auto volume = testing::MakeVolume(30, [](int tau, double x, double y) {
    return 0.5 + 0.3 * std::sin(0.35 * x + 0.05 * tau) * std::cos(0.3 * y) + 0.002 * x;
  });
  const std::shared_ptr<const CostVolume> view = volume->Reframed(Pose2{2.3, -1.1, 0.35}, 0.25);
  for (const char* aggregation : {"topk", "mean"}) {
    GridEnergy::Options options;
    options.aggregation = aggregation;
    GridEnergy energy(view, VehicleParameters{}, options);
    GridEnergy unshifted(volume, VehicleParameters{}, options);
    for (int trial = 0; trial < 6; ++trial) {
      const Trajectory x = testing::RandomTrajectory(70 + trial);
      double value = 0.0, reference = 0.0, plain = 0.0;
      TrajectoryGradient grad, reference_grad;
      ASSERT_TRUE(energy.Evaluate(x, &value, &grad));
      ASSERT_TRUE(EvaluateGridEnergyReference(*view, energy.lattice(), energy.aggregation(),
                                              energy.selected_points(), x, &reference,
                                              &reference_grad));
      ASSERT_TRUE(unshifted.Evaluate(x, &plain, nullptr));
      EXPECT_NEAR(value, reference, 1e-9) << aggregation << " " << trial;
      EXPECT_GT(std::abs(value - plain), 1e-3) << aggregation << " " << trial;
      for (int k = 0; k < x.size(); ++k) {
        for (int c = 0; c < 3; ++c) {
          EXPECT_NEAR(grad(k, c), reference_grad(k, c), 1e-8) << aggregation << " " << k;
        }
      }
      if (std::string(aggregation) != "mean") continue;
      const double h = 1e-6;
      for (int k : {1, 10, 30}) {
        for (int c = 0; c < 3; ++c) {
          Trajectory plus = x, minus = x;
          double* p =
              c == 0 ? &plus.poses[k].x : (c == 1 ? &plus.poses[k].y : &plus.poses[k].heading);
          double* m =
              c == 0 ? &minus.poses[k].x : (c == 1 ? &minus.poses[k].y : &minus.poses[k].heading);
          *p += h;
          *m -= h;
          double ep = 0.0, em = 0.0;
          ASSERT_TRUE(energy.Evaluate(plus, &ep, nullptr));
          ASSERT_TRUE(energy.Evaluate(minus, &em, nullptr));
          EXPECT_NEAR(grad(k, c), (ep - em) / (2 * h), 2e-4) << "pose " << k << " component " << c;
        }
      }
    }
  }
}

// A deferred volume's source copying the values of a computed one, block by block.
class CopySource : public DeferredSlices {
 public:
  explicit CopySource(std::shared_ptr<const CostVolume> from) : from_(std::move(from)) {}
  void Compute(const CellBlock& b, float* data) override {
    const GridSpec& g = from_->spec();
    for (int tau = b.tau_begin; tau < b.tau_end; ++tau) {
      for (int j = b.j_begin; j < b.j_end; ++j) {
        for (int i = b.i_begin; i < b.i_end; ++i) {
          data[(tau - 1) * g.cells() + j * g.size_x + i] = from_->At(tau, i, j);
        }
      }
    }
  }

 private:
  std::shared_ptr<const CostVolume> from_;
};

// The energy on a deferred volume (in its own frame and reframed) equals the energy on the
// computed one bit for bit, value and gradient, for trajectories inside, across and outside the
// grid, after computing only the blocks their footprints read.
TEST(GridEnergyTest, DeferredVolumeGivesTheComputedVolumesEnergyFromTheBlocksRead) {
  const auto computed = testing::MakeVolume(30, [](int tau, double x, double y) {
    return 0.5 + 0.3 * std::sin(0.35 * x + 0.05 * tau) * std::cos(0.3 * y) + 0.002 * x;
  });
  const int all_blocks = 25 * 25 * 4;  // 400 x 400 cells in blocks of 16, 30 slices in 4 groups
  for (const bool reframe : {false, true}) {
    auto deferred = std::make_shared<CostVolume>(computed->spec(), 30, 0.1);
    deferred->Defer(std::make_shared<CopySource>(computed));
    std::shared_ptr<const CostVolume> a = computed, b = deferred;
    if (reframe) {
      a = computed->Reframed(Pose2{2.3, -1.1, 0.35}, 0.25);
      b = deferred->Reframed(Pose2{2.3, -1.1, 0.35}, 0.25);
    }
    GridEnergy on_computed(a, VehicleParameters{}, GridEnergy::Options{});
    GridEnergy on_deferred(b, VehicleParameters{}, GridEnergy::Options{});
    for (int trial = 0; trial < 8; ++trial) {
      Trajectory x = testing::RandomTrajectory(90 + trial);
      if (trial >= 6) {  // across the grid's edge, and outside it
        for (Pose2& p : x.poses) p.x += trial == 6 ? 45.0 : 80.0;
      }
      double va = 0.0, vb = 0.0;
      TrajectoryGradient ga, gb;
      ASSERT_EQ(on_computed.Evaluate(x, &va, &ga), on_deferred.Evaluate(x, &vb, &gb));
      EXPECT_EQ(va, vb) << reframe << " " << trial;
      ASSERT_EQ(ga.rows(), gb.rows());
      for (int k = 0; k < x.size(); ++k) {
        for (int c = 0; c < 3; ++c) EXPECT_EQ(ga(k, c), gb(k, c)) << k << " " << c;
      }
    }
    EXPECT_GT(deferred->computed_blocks(), 0);
    EXPECT_LT(deferred->computed_blocks(), all_blocks / 4) << reframe;
  }
}

// How far from an agent the gradient reaches, at the shipped grid (0.5 m cells, lattice at the
// resolution, top-10): an occupied half-plane y > 3 m (binary, as oracle occupancy), the ego
// (2 m wide) beside it with a gap g between its left side and the first occupied cell's edge.
// Without a margin the gradient is zero at every gap > 0 (psi is read between cell centres, and
// the outermost lattice row lies a quarter metre inside the footprint): guidance cannot push a
// plan away before its footprint already touches the agent. A margin m gives it a reach of
// m - 0.5 m: the fall-off is measured from the occupied cell's centre (a quarter metre inside the
// agent) to the outermost lattice point (a quarter metre inside the ego).
double LargestGapWithGradient(double margin) {
  GridSpec spec;
  spec.size_x = 80;
  spec.size_y = 80;
  spec.resolution = 0.5;
  spec.origin_x = -20.0;
  spec.origin_y = -20.0;
  std::vector<float> occupancy(spec.cells(), 0.0f);
  for (int j = 0; j < spec.size_y; ++j) {
    for (int i = 0; i < spec.size_x; ++i) {
      occupancy[j * spec.size_x + i] = spec.CellCenterY(j) > 3.0 ? 1.0f : 0.0f;
    }
  }
  ApplyOccupancyMargin(spec, 1, margin, &occupancy);
  const auto volume =
      FuseCostVolume(spec, occupancy, 1, std::vector<float>(spec.cells(), 0.0f), 1.0, 0.1);
  GridEnergy::Options options;
  options.k = 10;
  GridEnergy energy(volume, SquareVehicle(), options);
  double largest = 0.0;
  for (double gap = 0.01; gap < 4.0; gap += 0.02) {
    Trajectory traj = Stationary(2, 0.0, 3.0 - 1.0 - gap);  // left side at y = 3 - gap
    double value = 0.0;
    TrajectoryGradient grad;
    EXPECT_TRUE(energy.Evaluate(traj, &value, &grad));
    if (std::abs(grad(1, 1)) > 0.0) {
      EXPECT_GT(grad(1, 1), 0.0) << "dE/dy must point towards the agent, gap " << gap;
      largest = gap;
    }
  }
  return largest;
}

TEST(GridEnergyTest, GradientReachIsZeroWithoutAMarginAndTheMarginLessHalfACellWithIt) {
  EXPECT_EQ(LargestGapWithGradient(0.0), 0.0);
  EXPECT_NEAR(LargestGapWithGradient(1.0), 0.5, 0.02);
  EXPECT_NEAR(LargestGapWithGradient(2.0), 1.5, 0.02);
}

}  // namespace
}  // namespace g2dp
