// Every registered guidance strategy, from one guidance node: the builder parses once and declares
// what its terms read; the hook it builds for a call is named as registered, evaluates a finite
// gradient with the pose-0 rows zero (the current state is pinned) at S random samples, reports
// finite energies, scale >= 0 and inner_steps >= 1, is inactive outside its window, and is
// deterministic (two builds from one builder give the same gradient). A new strategy registered
// in RegisterBuiltinStrategies is checked here without a new test.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "guidance/energy_registry.h"
#include "guidance/guidance_strategy.h"
#include "tests/guidance/guidance_test_util.h"

namespace g2dp {
namespace {

using testing::Builtins;

// Normalised rows (x~, y~, c, s) of S random ego-frame trajectories, 31 poses each.
std::vector<double> RandomRows(int samples) {
  std::vector<double> rows;
  for (int s = 0; s < samples; ++s) {
    const Trajectory t = testing::RandomTrajectory(40 + s);
    for (const Pose2& p : t.poses) {
      rows.push_back((p.x - NormalisedState::kMean[0]) / NormalisedState::kStd[0]);
      rows.push_back((p.y - NormalisedState::kMean[1]) / NormalisedState::kStd[1]);
      rows.push_back(std::cos(p.heading));
      rows.push_back(std::sin(p.heading));
    }
  }
  return rows;
}

SamplerStep Step(int step, int samples) {
  SamplerStep st;
  st.step = step;
  st.t = 0.05;
  st.alpha = 0.98;
  st.sigma = std::sqrt(1.0 - st.alpha * st.alpha);
  st.num_samples = samples;
  st.num_poses = 31;
  return st;
}

class GuidanceStrategyConformanceTest : public ::testing::TestWithParam<std::string> {};

TEST_P(GuidanceStrategyConformanceTest, BuildsAFiniteDeterministicHook) {
  const ConfigNode node = ConfigNode::FromString(
      "strategy: " + GetParam() +
      "\nscale: 2.0\nwindow: [3, 4]\nterms:\n  - {name: route, weight: 1.0}\n"
      "  - {name: comfort, weight: 0.1}\n");
  const auto builder = ReadGuidance(node, Builtins().strategies, Builtins().energies);
  const EnergyContext ctx = testing::MakeCheckContext(1);
  const auto hook = builder->Build(ctx);
  EXPECT_EQ(hook->name(), GetParam());
  EXPECT_GE(hook->inner_steps(), 1);
  EXPECT_FALSE(hook->ActiveAt(Step(9, 2))) << "active outside its window";

  constexpr int kSamples = 3;
  const std::vector<double> x0 = RandomRows(kSamples);
  std::vector<double> grad(x0.size(), 1e300), energies(kSamples, -1.0);
  ASSERT_TRUE(hook->EnergyGradient(Step(3, kSamples), x0.data(), grad.data(), energies.data()));
  for (int s = 0; s < kSamples; ++s) {
    EXPECT_TRUE(std::isfinite(energies[s])) << s;
    for (int c = 0; c < 4; ++c) EXPECT_EQ(grad[s * 31 * 4 + c], 0.0) << "pose 0 of sample " << s;
  }
  for (double g : grad) ASSERT_TRUE(std::isfinite(g));
  const double scale = hook->Scale(Step(3, kSamples));
  EXPECT_TRUE(std::isfinite(scale) && scale >= 0.0) << scale;

  std::vector<double> again(x0.size(), 0.0);
  ASSERT_TRUE(
      builder->Build(ctx)->EnergyGradient(Step(3, kSamples), x0.data(), again.data(), nullptr));
  EXPECT_EQ(again, grad);
}

TEST_P(GuidanceStrategyConformanceTest, BadOptionsAreConfigErrors) {
  const ConfigNode node = ConfigNode::FromString("strategy: " + GetParam() + "\nscael: 1.0\n");
  EXPECT_THROW(ReadGuidance(node, Builtins().strategies, Builtins().energies), ConfigError);
}

INSTANTIATE_TEST_SUITE_P(AllRegisteredStrategies, GuidanceStrategyConformanceTest,
                         ::testing::ValuesIn(Builtins().strategies.Names()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

TEST(GuidanceStrategyRegistryTest, UnknownStrategyIsANearMissError) {
  try {
    ReadGuidance(ConfigNode::FromString("strategy: weighted_sun"), Builtins().strategies,
                 Builtins().energies);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'weighted_sum'"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(ReadGuidance(ConfigNode::FromString("{}"), Builtins().strategies, Builtins().energies)
                ->needs()
                .ToString(),
            "nothing");
}

}  // namespace
}  // namespace g2dp
