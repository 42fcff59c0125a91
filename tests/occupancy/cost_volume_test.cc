#include "occupancy/cost_volume.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace g2dp {
namespace {

GridSpec SmallGrid() {
  GridSpec g;
  g.size_x = 12;
  g.size_y = 9;
  g.resolution = 0.5;
  g.origin_x = -2.0;
  g.origin_y = -3.0;
  return g;
}

CostVolume RandomVolume(int slices, unsigned seed) {
  CostVolume v(SmallGrid(), slices, 0.1);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int tau = 1; tau <= slices; ++tau) {
    for (int c = 0; c < v.spec().cells(); ++c) v.slice(tau)[c] = u(rng);
  }
  return v;
}

TEST(CostVolumeTest, ExactValuesAtCellCentres) {
  const CostVolume v = RandomVolume(2, 1);
  const GridSpec& g = v.spec();
  for (int tau = 1; tau <= 2; ++tau) {
    for (int j = 0; j < g.size_y; ++j) {
      for (int i = 0; i < g.size_x; ++i) {
        const CostSample s = v.Query(tau, g.CellCenterX(i), g.CellCenterY(j));
        EXPECT_NEAR(s.value, v.At(tau, i, j), 1e-12) << i << "," << j;
      }
    }
  }
}

TEST(CostVolumeTest, LayoutIsRowMajorWithRowsAlongY) {
  CostVolume v(SmallGrid(), 3, 0.1);
  v.slice(2)[4 * v.spec().size_x + 7] = 0.75f;
  EXPECT_EQ(v.At(2, 7, 4), 0.75f);
  EXPECT_NEAR(v.Query(2, v.spec().CellCenterX(7), v.spec().CellCenterY(4)).value, 0.75, 1e-12);
  EXPECT_EQ(v.Query(1, v.spec().CellCenterX(7), v.spec().CellCenterY(4)).value, 0.0);
}

TEST(CostVolumeTest, BilinearReproducesAnAffineFieldWithItsGradient) {
  CostVolume v(SmallGrid(), 1, 0.1);
  const GridSpec& g = v.spec();
  for (int j = 0; j < g.size_y; ++j) {
    for (int i = 0; i < g.size_x; ++i) {
      v.slice(1)[j * g.size_x + i] =
          static_cast<float>(0.5 + 0.25 * g.CellCenterX(i) - 0.125 * g.CellCenterY(j));
    }
  }
  const CostSample s = v.Query(1, 1.1, -0.37);
  EXPECT_NEAR(s.value, 0.5 + 0.25 * 1.1 + 0.125 * 0.37, 1e-6);
  EXPECT_NEAR(s.d_dx, 0.25, 1e-6);
  EXPECT_NEAR(s.d_dy, -0.125, 1e-6);
}

TEST(CostVolumeTest, GradientMatchesFiniteDifferencesAtRandomPoints) {
  const CostVolume v = RandomVolume(3, 7);
  const GridSpec& g = v.spec();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(g.CellCenterX(0), g.CellCenterX(g.size_x - 1));
  std::uniform_real_distribution<double> uy(g.CellCenterY(0), g.CellCenterY(g.size_y - 1));
  std::uniform_real_distribution<double> ut(1.0, 3.0);
  const double h = 1e-6;
  int checked = 0;
  for (int n = 0; n < 500; ++n) {
    const double x = ux(rng), y = uy(rng), tau = ut(rng);
    // Skip points within 2h of a cell-centre line, where the bilinear field has a kink.
    const double fx = (x - g.origin_x) / g.resolution - 0.5;
    const double fy = (y - g.origin_y) / g.resolution - 0.5;
    const double kink = 2 * h / g.resolution;
    if (std::abs(fx - std::round(fx)) < kink || std::abs(fy - std::round(fy)) < kink) continue;
    const CostSample s = v.Query(tau, x, y);
    const double gx = (v.Query(tau, x + h, y).value - v.Query(tau, x - h, y).value) / (2 * h);
    const double gy = (v.Query(tau, x, y + h).value - v.Query(tau, x, y - h).value) / (2 * h);
    EXPECT_NEAR(s.d_dx, gx, 1e-5 * (1 + std::abs(gx)));
    EXPECT_NEAR(s.d_dy, gy, 1e-5 * (1 + std::abs(gy)));
    ++checked;
  }
  EXPECT_GT(checked, 400);
}

TEST(CostVolumeTest, OutsideTheStencilCostsOneWithZeroGradient) {
  const CostVolume v = RandomVolume(1, 5);
  const GridSpec& g = v.spec();
  const double x_lo = g.CellCenterX(0), x_hi = g.CellCenterX(g.size_x - 1);
  const double y_lo = g.CellCenterY(0), y_hi = g.CellCenterY(g.size_y - 1);
  const double ym = 0.5 * (y_lo + y_hi), xm = 0.5 * (x_lo + x_hi);
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{{x_lo - 1e-9, ym},
                                                                   {x_hi + 1e-9, ym},
                                                                   {xm, y_lo - 1e-9},
                                                                   {xm, y_hi + 1e-9},
                                                                   {g.origin_x, ym},
                                                                   {-1e6, 1e6},
                                                                   {x_hi + 100, y_hi + 100}}) {
    const CostSample s = v.Query(1, x, y);
    EXPECT_EQ(s.value, 1.0) << x << "," << y;
    EXPECT_EQ(s.d_dx, 0.0);
    EXPECT_EQ(s.d_dy, 0.0);
  }
  // Exactly on the half-cell margin the stencil is inside: the value is the edge cell's.
  EXPECT_NEAR(v.Query(1, x_hi, y_hi).value, v.At(1, g.size_x - 1, g.size_y - 1), 1e-12);
  EXPECT_NEAR(v.Query(1, x_lo, y_lo).value, v.At(1, 0, 0), 1e-12);
}

TEST(CostVolumeTest, NonFiniteQueriesReturnNaN) {
  const CostVolume v = RandomVolume(2, 2);
  EXPECT_TRUE(std::isnan(v.Query(1, std::nan(""), 0.0).value));
  EXPECT_TRUE(std::isnan(v.Query(std::nan(""), 0.0, 0.0).value));
  EXPECT_TRUE(std::isnan(v.Query(1, 0.0, INFINITY).value));
}

TEST(CostVolumeTest, FractionalTauInterpolatesAndClamps) {
  CostVolume v(SmallGrid(), 3, 0.1);
  for (int tau = 1; tau <= 3; ++tau) {
    for (int c = 0; c < v.spec().cells(); ++c) v.slice(tau)[c] = 0.1f * tau;
  }
  EXPECT_NEAR(v.Query(1.25, 0.0, 0.0).value, 0.75 * 0.1 + 0.25 * 0.2, 1e-6);
  EXPECT_NEAR(v.Query(2.5, 0.0, 0.0).value, 0.25, 1e-6);
  EXPECT_NEAR(v.Query(0.2, 0.0, 0.0).value, 0.1, 1e-6);
  EXPECT_NEAR(v.Query(7.0, 0.0, 0.0).value, 0.3, 1e-6);
  EXPECT_NEAR(v.QueryAtTime(0.15, 0.0, 0.0).value, 0.15, 1e-6);
  EXPECT_NEAR(v.QueryAtTime(0.3, 0.0, 0.0).value, 0.3, 1e-6);
  // Outside the grid the time interpolation keeps the boundary rule.
  EXPECT_EQ(v.Query(1.5, 100.0, 0.0).value, 1.0);
}

TEST(CostVolumeTest, FusionGammaZeroAndOneReduceToRouteAndOccupancy) {
  const GridSpec g = SmallGrid();
  const int slices = 2;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> occ(slices * g.cells()), route(g.cells());
  for (float& x : occ) x = u(rng);
  for (float& x : route) x = u(rng);
  const auto only_route = FuseCostVolume(g, occ, slices, route, 0.0, 0.1);
  const auto only_occ = FuseCostVolume(g, occ, slices, route, 1.0, 0.1);
  const auto mixed = FuseCostVolume(g, occ, slices, route, 0.95, 0.1);
  for (int tau = 1; tau <= slices; ++tau) {
    for (int c = 0; c < g.cells(); ++c) {
      const float o = occ[(tau - 1) * g.cells() + c];
      EXPECT_EQ(only_route->slice(tau)[c], route[c]);
      EXPECT_EQ(only_occ->slice(tau)[c], o);
      EXPECT_NEAR(mixed->slice(tau)[c], 0.95 * o + 0.05 * route[c], 1e-6);
    }
  }
  EXPECT_EQ(mixed->num_slices(), slices);
  EXPECT_DOUBLE_EQ(mixed->slice_dt(), 0.1);
}

TEST(CostVolumeTest, FusionRejectsBadSizesAndGamma) {
  const GridSpec g = SmallGrid();
  std::vector<float> occ(2 * g.cells()), route(g.cells());
  EXPECT_THROW(FuseCostVolume(g, occ, 3, route, 0.5, 0.1), std::invalid_argument);
  EXPECT_THROW(FuseCostVolume(g, occ, 2, std::vector<float>(3), 0.5, 0.1), std::invalid_argument);
  EXPECT_THROW(FuseCostVolume(g, occ, 2, route, 1.5, 0.1), std::invalid_argument);
}

TEST(CostVolumeTest, InvalidGridIsRejectedWithAReason) {
  GridSpec g = SmallGrid();
  g.resolution = 0.0;
  std::string error;
  EXPECT_FALSE(g.IsValid(&error));
  EXPECT_NE(error.find("resolution"), std::string::npos);
  EXPECT_THROW(CostVolume(g, 2, 0.1), std::invalid_argument);
  EXPECT_THROW(CostVolume(SmallGrid(), 0, 0.1), std::invalid_argument);
  EXPECT_THROW(CostVolume(SmallGrid(), 2, 0.0), std::invalid_argument);
}

TEST(CostVolumeTest, PaperSizeVolumeIs19Point2MB) {
  GridSpec g;
  g.size_x = g.size_y = 400;
  g.resolution = 0.25;
  CostVolume v(g, 30, 0.1);
  EXPECT_EQ(static_cast<size_t>(v.num_slices()) * v.spec().cells() * sizeof(float), 19200000u);
}

// A field f(X, Y, t) of world position and absolute time sampled into a volume built at ego pose
// `ego` (world) and call time `t0`: slice tau holds f at t0 + tau * 0.1 s, cells in ego frame.
template <typename Field>
CostVolume WorldVolume(const GridSpec& g, int slices, const Pose2& ego, double t0, Field f) {
  CostVolume v(g, slices, 0.1);
  for (int tau = 1; tau <= slices; ++tau) {
    for (int j = 0; j < g.size_y; ++j) {
      for (int i = 0; i < g.size_x; ++i) {
        const Vec2 w = ToGlobal(ego, Vec2(g.CellCenterX(i), g.CellCenterY(j)));
        v.slice(tau)[j * g.size_x + i] = static_cast<float>(f(w.x(), w.y(), t0 + 0.1 * tau));
      }
    }
  }
  return v;
}

GridSpec ReuseGrid() {
  GridSpec g;
  g.size_x = g.size_y = 120;
  g.resolution = 0.25;
  g.origin_x = g.origin_y = -15.0;
  return g;
}

// The prediction of call A reframed into call B (0.2 s later, ego moved and turned) answers B's
// queries as B's own volume does: exactly for a field affine in space and time (bilinear
// interpolation reproduces it), with the rotated gradient; slices past A's horizon hold its last.
TEST(CostVolumeReuseTest, ReframedVolumeEqualsTheLaterFramesVolumeForAnAffineField) {
  const GridSpec g = ReuseGrid();
  const Pose2 ego_a{10.0, 5.0, 0.3}, ego_b{11.6, 5.7, 0.42};
  const auto f = [](double x, double y, double t) { return 0.2 + 0.01 * x - 0.02 * y + 0.05 * t; };
  const CostVolume a = WorldVolume(g, 10, ego_a, 1.0, f);
  const CostVolume b = WorldVolume(g, 10, ego_b, 1.2, f);
  const auto view = a.Reframed(ToLocal(ego_a, ego_b), 0.2);
  EXPECT_TRUE(view->reframed());
  EXPECT_NEAR(view->tau_offset(), 2.0, 1e-12);
  EXPECT_EQ(view->slice(3), a.slice(3));  // shared, not copied
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-8.0, 8.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double tau = 1.0 + 7.0 * (trial % 8) / 7.0;  // A's slice tau + 2 <= 10
    const double x = u(rng), y = u(rng);
    const CostSample got = view->Query(tau, x, y);
    const CostSample want = b.Query(tau, x, y);
    ASSERT_NEAR(got.value, want.value, 2e-6) << trial;
    ASSERT_NEAR(got.d_dx, want.d_dx, 1e-4) << trial;
    ASSERT_NEAR(got.d_dy, want.d_dy, 1e-4) << trial;
  }
  // Past A's horizon: B's tau 9 is A's tau 11 > 10, which holds A's slice 10 (time 2.0 s).
  const Vec2 p_a = ToLocal(ego_a, ToGlobal(ego_b, Vec2(1.0, -2.0)));
  EXPECT_NEAR(view->Query(9.0, 1.0, -2.0).value, a.Query(10.0, p_a.x(), p_a.y()).value, 1e-9);
  EXPECT_NEAR(view->Query(9.0, 1.0, -2.0).value,
              f(ToGlobal(ego_b, Vec2(1.0, -2.0)).x(), ToGlobal(ego_b, Vec2(1.0, -2.0)).y(), 2.0),
              2e-6);
  EXPECT_THROW(a.Reframed(Pose2{}, -0.1), std::invalid_argument);
}

// A moving agent (a smooth blob at 8 m/s) seen from a moving, turning ego: the reframed
// prediction matches the later call's own within the bilinear interpolation error, and the same
// slices read without the frame and time shift do not.
TEST(CostVolumeReuseTest, ReframedVolumeTracksAMovingAgentWithinInterpolationError) {
  const GridSpec g = ReuseGrid();
  const Pose2 ego_a{0.0, 0.0, 0.0}, ego_b{1.5, 0.1, 0.08};
  const auto blob = [](double x, double y, double t) {
    const double cx = 6.0 + 8.0 * t, cy = 3.0;
    return std::exp(-((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (2.0 * 1.5 * 1.5));
  };
  const CostVolume a = WorldVolume(g, 30, ego_a, 0.0, blob);
  const CostVolume b = WorldVolume(g, 30, ego_b, 0.3, blob);
  const auto view = a.Reframed(ToLocal(ego_a, ego_b), 0.3);
  double worst = 0.0, worst_naive = 0.0;
  for (int tau = 1; tau <= 10; ++tau) {
    for (double x = -6.0; x <= 12.0; x += 0.37) {
      for (double y = -4.0; y <= 8.0; y += 0.41) {
        const double want = b.Query(tau, x, y).value;
        worst = std::max(worst, std::abs(view->Query(tau, x, y).value - want));
        worst_naive = std::max(worst_naive, std::abs(a.Query(tau, x, y).value - want));
      }
    }
  }
  // Bilinear error <= res^2 / 8 (|f_xx| + |f_yy|) ~ 0.007 per grid, A's and B's.
  EXPECT_LT(worst, 0.015) << worst;
  EXPECT_GT(worst_naive, 0.2) << worst_naive;
}

// grad_B psi = R(f_theta)^T grad_A psi: the reframed gradient matches central differences of the
// reframed value, on a field with curvature.
TEST(CostVolumeReuseTest, ReframedGradientMatchesFiniteDifferences) {
  const GridSpec g = ReuseGrid();
  const CostVolume a = WorldVolume(g, 5, Pose2{}, 0.0, [](double x, double y, double t) {
    return 0.5 + 0.3 * std::sin(0.5 * x + 0.2 * t) * std::cos(0.4 * y);
  });
  const auto view = a.Reframed(Pose2{1.2, -0.7, 0.9}, 0.15);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-6.0, 6.0);
  const double h = 1e-5;
  for (int trial = 0; trial < 100; ++trial) {
    const double x = u(rng), y = u(rng), tau = 1.0 + trial % 3;
    const CostSample s = view->Query(tau, x, y);
    const double dx =
        (view->Query(tau, x + h, y).value - view->Query(tau, x - h, y).value) / (2 * h);
    const double dy =
        (view->Query(tau, x, y + h).value - view->Query(tau, x, y - h).value) / (2 * h);
    EXPECT_NEAR(s.d_dx, dx, 2e-3) << trial;
    EXPECT_NEAR(s.d_dy, dy, 2e-3) << trial;
  }
}

TEST(CostVolumeReuseTest, CopiesOwnTheirSlicesAndViewsShareThem) {
  CostVolume v = RandomVolume(2, 4);
  EXPECT_FALSE(v.reframed());
  EXPECT_FALSE(v.SharesData());
  CostVolume copy = v;
  copy.slice(1)[0] = 0.5f;
  EXPECT_NE(v.slice(1), copy.slice(1));
  {
    const auto view = v.Reframed(Pose2{}, 0.0);
    EXPECT_TRUE(v.SharesData());
    EXPECT_FALSE(view->reframed());
  }
  EXPECT_FALSE(v.SharesData());
}

// A deferred source of a known field, psi = 0.01 tau + 0.001 i + 0.0001 j, counting its blocks.
class FieldSource : public DeferredSlices {
 public:
  explicit FieldSource(const GridSpec& g) : g_(g) {}
  static float Value(int tau, int i, int j) { return 0.01f * tau + 0.001f * i + 0.0001f * j; }
  void Compute(const CellBlock& b, float* data) override {
    blocks.push_back(b);
    for (int tau = b.tau_begin; tau < b.tau_end; ++tau) {
      for (int j = b.j_begin; j < b.j_end; ++j) {
        for (int i = b.i_begin; i < b.i_end; ++i) {
          data[(tau - 1) * g_.cells() + j * g_.size_x + i] = Value(tau, i, j);
        }
      }
    }
  }
  std::vector<CellBlock> blocks;

 private:
  GridSpec g_;
};

GridSpec DeferredGrid() {  // 3 x 2 blocks of 16 cells, the last ones partial
  GridSpec g;
  g.size_x = 40;
  g.size_y = 20;
  g.resolution = 0.5;
  g.origin_x = -10.0;
  g.origin_y = -5.0;
  return g;
}

TEST(CostVolumeDeferredTest, AQueryComputesOnlyItsBlocksAndReadsTheField) {
  const GridSpec g = DeferredGrid();
  CostVolume v(g, 10, 0.1);  // two slice groups: 1-8, 9-10
  auto source = std::make_shared<FieldSource>(g);
  v.Defer(source);
  EXPECT_TRUE(v.deferred());
  // Cell (3, 2) at slice 4: block (0, 0) of group 0 only.
  const CostSample s = v.Query(4.0, g.CellCenterX(3), g.CellCenterY(2));
  EXPECT_FLOAT_EQ(s.value, FieldSource::Value(4, 3, 2));
  EXPECT_NEAR(s.d_dx, 0.001 / g.resolution, 1e-6);
  ASSERT_EQ(source->blocks.size(), 1u);
  EXPECT_EQ(v.computed_blocks(), 1);
  const CellBlock& b = source->blocks[0];
  EXPECT_EQ(b.tau_begin, 1);
  EXPECT_EQ(b.tau_end, 9);
  EXPECT_EQ(b.i_end, 16);
  EXPECT_EQ(b.j_end, 16);
  // Between slices 8 and 9 at the last column: the partial blocks of both groups.
  v.Query(8.5, g.CellCenterX(38) + 0.1, g.CellCenterY(17));
  ASSERT_EQ(source->blocks.size(), 3u);
  EXPECT_EQ(source->blocks[1].i_begin, 32);
  EXPECT_EQ(source->blocks[1].i_end, 40);
  EXPECT_EQ(source->blocks[1].j_end, 20);
  EXPECT_EQ(source->blocks[2].tau_begin, 9);
  EXPECT_EQ(source->blocks[2].tau_end, 11);
  // Computed blocks are not computed again; Prepare clamps to the grid.
  v.Query(4.0, g.CellCenterX(3), g.CellCenterY(2));
  v.Prepare(-5, 2, -3, 1, -3, 1);
  EXPECT_EQ(source->blocks.size(), 3u);
  v.Prepare(1, 1, 20, 20, 0, 0);
  EXPECT_EQ(source->blocks.size(), 4u);
  // slice() computes the rest: 3 x 2 blocks x 2 groups in all.
  EXPECT_FLOAT_EQ(v.slice(10)[19 * g.size_x + 39], FieldSource::Value(10, 39, 19));
  EXPECT_EQ(source->blocks.size(), 12u);
  EXPECT_FALSE(v.deferred());
  for (int tau = 1; tau <= 10; ++tau) {
    for (int j = 0; j < g.size_y; ++j) {
      for (int i = 0; i < g.size_x; ++i) ASSERT_EQ(v.At(tau, i, j), FieldSource::Value(tau, i, j));
    }
  }
}

TEST(CostVolumeDeferredTest, ViewsShareTheSourceCopiesComputeAndNullDrops) {
  const GridSpec g = DeferredGrid();
  CostVolume v(g, 10, 0.1);
  auto source = std::make_shared<FieldSource>(g);
  v.Defer(source);
  const auto view = v.Reframed(Pose2{1.0, 0.0, 0.0}, 0.2);
  EXPECT_TRUE(view->deferred());
  // The view reads (tau 2 + 2, x + 1) of the data: computed once, for both.
  const CostSample s = view->Query(2.0, g.CellCenterX(3) - 1.0, g.CellCenterY(2));
  EXPECT_FLOAT_EQ(s.value, FieldSource::Value(4, 3, 2));
  EXPECT_EQ(v.computed_blocks(), 1);
  v.Query(4.0, g.CellCenterX(3), g.CellCenterY(2));
  EXPECT_EQ(source->blocks.size(), 1u);
  // A copy owns computed values and no source.
  const CostVolume copy = v;
  EXPECT_FALSE(copy.deferred());
  EXPECT_EQ(source->blocks.size(), 12u);
  EXPECT_EQ(copy.At(10, 39, 19), FieldSource::Value(10, 39, 19));
  // Defer(nullptr) leaves the values as they are and computes nothing more.
  CostVolume w(g, 10, 0.1);
  auto other = std::make_shared<FieldSource>(g);
  w.Defer(other);
  w.Defer(nullptr);
  EXPECT_FALSE(w.deferred());
  EXPECT_EQ(w.At(1, 0, 0), 0.0f);
  EXPECT_TRUE(other->blocks.empty());
}

}  // namespace
}  // namespace g2dp
