// Guidance strategies as sampler hooks: the normalised-state chain rule, the step window, scale 0,
// the named config files, and a guided correction that moves x0 away from an obstacle.
#include "guidance/guidance_strategy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "core/energy.h"
#include "tests/guidance/guidance_test_util.h"
#include "tests/testing/test_energies.h"

namespace g2dp {
namespace {

using testing::Builtins;

// The hook of one call: the node parsed once (ReadGuidance), then built for `ctx`.
std::unique_ptr<SamplerHook> MakeGuidance(const GuidanceRegistry& strategies,
                                          const EnergyContext& ctx, const ConfigNode& node) {
  return ReadGuidance(node, strategies, Builtins().energies)->Build(ctx);
}

ConfigNode GuidanceFile(const std::string& name) {
  return ConfigNode::FromFile(std::string(G2DP_SOURCE_DIR) + "/experiments/configs/guidance/" +
                              name + ".yaml");
}

// The VP schedule of the sampler (beta 0.1 -> 20): alpha_t, sigma_t.
SamplerStep StepAt(int step, double t, int samples = 1, int poses = 31) {
  SamplerStep st;
  st.step = step;
  st.t = t;
  st.alpha = std::exp(-0.25 * t * t * (20.0 - 0.1) - 0.5 * t * 0.1);
  st.sigma = std::sqrt(1.0 - st.alpha * st.alpha);
  st.num_samples = samples;
  st.num_poses = poses;
  return st;
}

// Normalised rows of a trajectory (x~ = (x - 10) / 20, y~ = y / 20, cos, sin).
std::vector<double> Normalise(const Trajectory& traj) {
  std::vector<double> rows;
  for (const Pose2& p : traj.poses) {
    rows.push_back((p.x - 10.0) / 20.0);
    rows.push_back(p.y / 20.0);
    rows.push_back(std::cos(p.heading));
    rows.push_back(std::sin(p.heading));
  }
  return rows;
}

// What the sampler does with a hook (diffusion/dpm_solver.h): when active, inner_steps times
// x0 <- x0 - lambda sigma^2 / alpha * g, pose 0 untouched.
bool Correct(SamplerHook& hook, const SamplerStep& st, std::vector<double>* x0) {
  if (!hook.ActiveAt(st)) return false;
  std::vector<double> grad(x0->size());
  const double factor = hook.Scale(st) * st.sigma * st.sigma / st.alpha;
  for (int it = 0; it < hook.inner_steps(); ++it) {
    if (!hook.EnergyGradient(st, x0->data(), grad.data(), nullptr)) return false;
    for (size_t i = 0; i < x0->size(); ++i) {
      if (i % (4 * st.num_poses) >= 4) (*x0)[i] -= factor * grad[i];
    }
  }
  return true;
}

TEST(GuidanceStrategyTest, GradientChainRuleThroughNormalisationAndAtan2) {
  // Tracking energy: both position and heading parts carry gradient.
  const Trajectory reference = testing::RandomTrajectory(5);
  GuidanceOptions options;
  options.strategy = "weighted_sum";
  EnergyGuidance hook(std::make_unique<testing::QuadraticEnergy>(reference, std::vector<double>{}),
                      options, 0.1);
  const int samples = 2, poses = 31;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05), scale(0.8, 1.2);
  std::vector<double> x0;
  for (int s = 0; s < samples; ++s) {
    const std::vector<double> rows = Normalise(testing::RandomTrajectory(20 + s));
    for (size_t i = 0; i < rows.size(); ++i) {
      // (cos, sin) off the unit circle, as a denoiser produces them.
      x0.push_back(i % 4 >= 2 ? rows[i] * scale(rng) : rows[i] + jitter(rng));
    }
  }
  const SamplerStep st = StepAt(7, 0.0536, samples, poses);
  std::vector<double> grad(x0.size()), energies(samples);
  ASSERT_TRUE(hook.EnergyGradient(st, x0.data(), grad.data(), energies.data()));
  const double h = 1e-6;
  for (int s = 0; s < samples; ++s) {
    for (int k = 0; k < poses; ++k) {
      for (int c = 0; c < 4; ++c) {
        const size_t i = (s * poses + k) * 4 + c;
        if (k == 0) {
          EXPECT_EQ(grad[i], 0.0);
          continue;
        }
        std::vector<double> plus = x0, minus = x0;
        plus[i] += h;
        minus[i] -= h;
        std::vector<double> g(x0.size()), e_plus(samples), e_minus(samples);
        ASSERT_TRUE(hook.EnergyGradient(st, plus.data(), g.data(), e_plus.data()));
        ASSERT_TRUE(hook.EnergyGradient(st, minus.data(), g.data(), e_minus.data()));
        const double fd = (e_plus[s] - e_minus[s]) / (2.0 * h);
        EXPECT_NEAR(grad[i], fd, 1e-4 * (1.0 + std::abs(fd)))
            << "sample " << s << " pose " << k << " component " << c;
      }
    }
  }
}

TEST(GuidanceStrategyTest, MetresRoundTripThroughTheNormalisation) {
  const Trajectory traj = testing::RandomTrajectory(3);
  const std::vector<double> rows = Normalise(traj);
  Trajectory back;
  NormalisedToTrajectory(rows.data(), traj.size(), 0.1, &back);
  ASSERT_EQ(back.size(), traj.size());
  for (int k = 0; k < traj.size(); ++k) {
    EXPECT_NEAR(back.poses[k].x, traj.poses[k].x, 1e-12);
    EXPECT_NEAR(back.poses[k].y, traj.poses[k].y, 1e-12);
    EXPECT_NEAR(WrapAngle(back.poses[k].heading - traj.poses[k].heading), 0.0, 1e-12);
  }
  // The current state (0, 0, 0) is (-0.5, 0, 1, 0) normalised.
  EXPECT_DOUBLE_EQ(rows[0], -0.5);
  EXPECT_DOUBLE_EQ(rows[2], 1.0);
}

TEST(GuidanceStrategyTest, DefaultWindowIsThePapersStepsEightAndNine) {
  const EnergyContext ctx = testing::MakeCheckContext(1);
  auto hook = MakeGuidance(Builtins().strategies, ctx, GuidanceFile("grid").Child("guidance"));
  ASSERT_EQ(hook->name(), "weighted_sum");
  for (int step = 0; step <= 10; ++step) {
    EXPECT_EQ(hook->ActiveAt(StepAt(step, 0.05)), step == 7 || step == 8) << step;
  }
  // The shipped lambda is 2.5, chosen on `tune`, not the paper's 0.5
  // (experiments/configs/guidance/grid.yaml says why).
  EXPECT_DOUBLE_EQ(hook->Scale(StepAt(7, 0.05)), 2.5);
  EXPECT_EQ(hook->injection(), InjectionForm::kX0StraightThrough);
  EXPECT_EQ(hook->inner_steps(), 1);
}

TEST(GuidanceStrategyTest, DottedOverridesSwitchScaleWindowAndInjection) {
  ConfigNode file = GuidanceFile("grid");
  file.ApplyOverrides({"guidance.scale=0.8", "guidance.window=[6,9]", "guidance.injection=backprop",
                       "guidance.inner_steps=3"});
  const EnergyContext ctx = testing::MakeCheckContext(1);
  auto hook = MakeGuidance(Builtins().strategies, ctx, file.Child("guidance"));
  for (int step = 0; step <= 10; ++step) {
    EXPECT_EQ(hook->ActiveAt(StepAt(step, 0.05)), step >= 6 && step <= 9) << step;
  }
  EXPECT_DOUBLE_EQ(hook->Scale(StepAt(6, 0.05)), 0.8);
  EXPECT_EQ(hook->injection(), InjectionForm::kBackprop);
  EXPECT_EQ(hook->inner_steps(), 3);

  ConfigNode bad = GuidanceFile("grid");
  bad.ApplyOverride("guidance.window=[9,6]");
  EXPECT_THROW(ReadGuidance(bad.Child("guidance"), Builtins().strategies, Builtins().energies),
               ConfigError);
  ConfigNode step = GuidanceFile("grid");
  step.ApplyOverride("guidance.step_m=0.25");
  EXPECT_DOUBLE_EQ(MakeGuidance(Builtins().strategies, ctx, step.Child("guidance"))->step_m(),
                   0.25);
  for (const char* wrong : {"guidance.step_m=-0.1", "guidance.max_shift_m=0.5"}) {
    ConfigNode both = step;  // a negative step, or a step and a cap together
    both.ApplyOverride(wrong);
    try {
      ReadGuidance(both.Child("guidance"), Builtins().strategies, Builtins().energies);
      FAIL() << "expected ConfigError for " << wrong;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("step_m"), std::string::npos) << e.what();
    }
  }
  ConfigNode typo = GuidanceFile("grid");
  typo.ApplyOverride("guidance.scael=0.8");
  try {
    ReadGuidance(typo.Child("guidance"), Builtins().strategies, Builtins().energies);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'scale'"), std::string::npos) << e.what();
  }
}

TEST(GuidanceStrategyTest, NamedConfigFilesParse) {
  const std::vector<std::pair<std::string, std::string>> files = {
      {"unguided", "none"},
      {"grid", "weighted_sum"},
      {"grid_dagger", "weighted_sum"},
      {"sparse_oracle", "weighted_sum"},
      {"sparse_predicted", "weighted_sum"}};
  const EnergyContext ctx = testing::MakeCheckContext(2);
  for (const auto& [file, strategy] : files) {
    const ConfigNode node = GuidanceFile(file).Child("guidance");
    EXPECT_EQ(ReadOptions<GuidanceOptions>(node).strategy, strategy) << file;
    auto hook = MakeGuidance(Builtins().strategies, ctx, node);
    EXPECT_EQ(hook->name(), strategy) << file;
    EXPECT_EQ(hook->ActiveAt(StepAt(7, 0.05)), strategy != "none") << file;
  }
}

TEST(GuidanceStrategyTest, ScaleZeroAndTheNullStrategyLeaveX0BitForBit) {
  const EnergyContext ctx = testing::MakeCheckContext(4);
  ConfigNode zero = GuidanceFile("grid");
  zero.ApplyOverride("guidance.scale=0");
  auto zero_hook = MakeGuidance(Builtins().strategies, ctx, zero.Child("guidance"));
  auto null_hook =
      MakeGuidance(Builtins().strategies, ctx, GuidanceFile("unguided").Child("guidance"));
  const std::vector<double> original = Normalise(testing::RandomTrajectory(9));
  for (SamplerHook* hook : {zero_hook.get(), null_hook.get()}) {
    for (int step = 0; step <= 10; ++step) {
      std::vector<double> x0 = original;
      EXPECT_FALSE(Correct(*hook, StepAt(step, 0.05), &x0));
      EXPECT_EQ(std::memcmp(x0.data(), original.data(), x0.size() * sizeof(double)), 0);
    }
  }
}

TEST(GuidanceStrategyTest, OutsideTheWindowNothingChanges) {
  const EnergyContext ctx = testing::MakeCheckContext(4);
  auto hook = MakeGuidance(Builtins().strategies, ctx, GuidanceFile("grid").Child("guidance"));
  const std::vector<double> original = Normalise(testing::RandomTrajectory(9));
  for (int step = 0; step <= 10; ++step) {
    std::vector<double> x0 = original;
    const bool corrected = Correct(*hook, StepAt(step, 0.05), &x0);
    const bool same = std::memcmp(x0.data(), original.data(), x0.size() * sizeof(double)) == 0;
    EXPECT_EQ(corrected, step == 7 || step == 8) << step;
    EXPECT_EQ(same, !corrected) << step;
    EXPECT_EQ(std::memcmp(x0.data(), original.data(), 4 * sizeof(double)), 0);  // pose 0
  }
}

TEST(GuidanceStrategyTest, GridGuidanceMovesAStraightPathAwayFromAnObstacle) {
  // A smooth obstacle on the straight path, slightly right of it (y = -0.6 m), at x = 15 m.
  EnergyContext ctx = testing::MakeCheckContext(1);
  ctx.cost_volume = testing::MakeVolume(30, [](int, double x, double y) {
    const double d2 = (x - 15.0) * (x - 15.0) + (y + 0.6) * (y + 0.6);
    return std::exp(-d2 / (2.0 * 1.5 * 1.5));
  });
  // At the paper's lambda 0.5 each correction is a small descent step; the shipped 20 overshoots
  // a bump this steep (1.5 m wide) in one step.
  ConfigNode file = GuidanceFile("grid");
  file.ApplyOverride("guidance.scale=0.5");
  auto grid = MakeGuidance(Builtins().strategies, ctx, file.Child("guidance"));
  auto none = MakeGuidance(Builtins().strategies, ctx, GuidanceFile("unguided").Child("guidance"));
  const Trajectory straight = testing::StraightTrajectory(5.0);  // reaches x = 15 m
  const std::vector<double> original = Normalise(straight);

  std::vector<double> guided = original, unguided = original;
  const SamplerStep st = StepAt(7, 0.0536);
  std::vector<double> grad(original.size());
  std::vector<double> energies(1);
  ASSERT_TRUE(grid->EnergyGradient(st, original.data(), grad.data(), energies.data()));
  const double initial_energy = energies[0];
  ASSERT_GT(initial_energy, 1.0);
  double previous = initial_energy;
  for (int it = 0; it < 10; ++it) {
    ASSERT_TRUE(Correct(*grid, st, &guided));
    EXPECT_FALSE(Correct(*none, st, &unguided));
    ASSERT_TRUE(grid->EnergyGradient(st, guided.data(), grad.data(), energies.data()));
    EXPECT_LE(energies[0], previous + 1e-9) << "iteration " << it;
    previous = energies[0];
  }
  EXPECT_LT(previous, 0.7 * initial_energy);
  EXPECT_EQ(unguided, original);
  Trajectory moved;
  NormalisedToTrajectory(guided.data(), straight.size(), 0.1, &moved);
  EXPECT_EQ(moved.poses[0].x, straight.poses[0].x);
  double lateral_near_obstacle = 0.0;
  int count = 0;
  for (int k = 1; k < moved.size(); ++k) {
    if (straight.poses[k].x < 10.0) continue;
    lateral_near_obstacle += moved.poses[k].y;
    ++count;
  }
  ASSERT_GT(count, 0);
  EXPECT_GT(lateral_near_obstacle / count, 0.2);  // pushed left, away from the obstacle
}

TEST(GuidanceStrategyTest, NonFiniteSampleReportsFailureWithZeroGradient) {
  const EnergyContext ctx = testing::MakeCheckContext(1);
  auto hook = MakeGuidance(Builtins().strategies, ctx, GuidanceFile("grid").Child("guidance"));
  std::vector<double> x0 = Normalise(testing::RandomTrajectory(2));
  x0[4 * 5 + 1] = std::nan("");
  std::vector<double> grad(x0.size(), 7.0);
  EXPECT_FALSE(hook->EnergyGradient(StepAt(7, 0.05), x0.data(), grad.data(), nullptr));
  for (double g : grad) EXPECT_EQ(g, 0.0);
}

}  // namespace
}  // namespace g2dp
