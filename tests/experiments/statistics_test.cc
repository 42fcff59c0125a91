// Bootstrap intervals: known answers (a constant sample, a fair coin's standard error), the
// paired delta's narrowing when scenario difficulty is shared, determinism by seed, formatting,
// and bad input.
#include "experiments/report/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace g2dp {
namespace {

TEST(BootstrapTest, ConstantSampleHasAZeroWidthInterval) {
  const Interval i = BootstrapMean(std::vector<double>(40, 0.7));
  EXPECT_DOUBLE_EQ(i.estimate, 0.7);
  EXPECT_DOUBLE_EQ(i.low, 0.7);
  EXPECT_DOUBLE_EQ(i.high, 0.7);
  EXPECT_EQ(i.n, 40);
}

TEST(BootstrapTest, CoinFlipsMatchTheNormalApproximation) {
  // 100 values, half 0 and half 1: mean 0.5, standard error 0.05, so the 95 % interval is about
  // 0.5 +- 1.96 * 0.05 = [0.402, 0.598].
  std::vector<double> values(100, 0.0);
  for (int i = 0; i < 50; ++i) values[i] = 1.0;
  const Interval i = BootstrapMean(values);
  EXPECT_DOUBLE_EQ(i.estimate, 0.5);
  EXPECT_NEAR(i.low, 0.402, 0.02);
  EXPECT_NEAR(i.high, 0.598, 0.02);
  EXPECT_TRUE(i.ExcludesZero());  // 0 is far outside [0.40, 0.60]
  BootstrapOptions wide;
  wide.level = 0.99;
  const Interval w = BootstrapMean(values, wide);
  EXPECT_LT(w.low, i.low);
  EXPECT_GT(w.high, i.high);
}

TEST(BootstrapTest, PairingRemovesSharedDifficulty) {
  // Scenario difficulty varies a lot; the variant adds 0.05 +- a little on every scenario.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> difficulty(0.0, 1.0), noise(-0.02, 0.02);
  std::vector<double> before, after;
  for (int i = 0; i < 150; ++i) {
    before.push_back(difficulty(rng));
    after.push_back(before.back() + 0.05 + noise(rng));
  }
  const Interval paired = PairedBootstrapDelta(before, after);
  EXPECT_NEAR(paired.estimate, 0.05, 0.005);
  EXPECT_TRUE(paired.ExcludesZero());
  EXPECT_LT(paired.half_width(), 0.01);
  // Unpaired, the same difference is lost in the spread of either mean.
  EXPECT_GT(BootstrapMean(before).half_width(), 0.04);
}

TEST(BootstrapTest, DeterministicBySeed) {
  std::vector<double> values;
  for (int i = 0; i < 60; ++i) values.push_back(std::sin(i));
  const Interval a = BootstrapMean(values), b = BootstrapMean(values);
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
  BootstrapOptions other;
  other.seed = 7;
  const Interval c = BootstrapMean(values, other);
  EXPECT_TRUE(c.low != a.low || c.high != a.high);
}

TEST(BootstrapTest, FormatsCellsAndMarksDifferences) {
  Interval i;
  i.estimate = 0.8078;
  i.low = 0.781;
  i.high = 0.8322;
  EXPECT_EQ(FormatInterval(i, 100.0), "80.78 [78.10, 83.22]");
  Interval d;
  d.estimate = -0.0121;
  d.low = -0.043;
  d.high = 0.0164;
  EXPECT_EQ(FormatInterval(d, 100.0, true), "-1.21 [-4.30, +1.64]");
  d.high = -0.001;
  EXPECT_EQ(FormatInterval(d, 100.0, true), "-1.21 [-4.30, -0.10] *");
}

TEST(QuantileTest, InterpolatesBetweenOrderStatistics) {
  const std::vector<double> v = {4.0, 1.0, 3.0, 2.0};  // sorted 1 2 3 4
  EXPECT_DOUBLE_EQ(Quantile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.9), 3.7);  // h = 2.7
  EXPECT_DOUBLE_EQ(Quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Quantile(v, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(Quantile({7.0}, 0.5), 7.0);
  EXPECT_THROW(Quantile({}, 0.5), std::invalid_argument);
  EXPECT_THROW(Quantile(v, 1.5), std::invalid_argument);
}

TEST(QuantileTest, LatencyLineNamesMedianP90MaxCallsAndWorkers) {
  EXPECT_EQ(PlannerLatencyLine({10.0, 30.0, 20.0}, 2),
            "planner ms per call: median 20.00, p90 28.00, max 30.00 over 3 calls, 2 workers");
  EXPECT_EQ(PlannerLatencyLine({}, 1), "planner ms per call: no calls");
}

TEST(BootstrapTest, BadInputIsRejected) {
  EXPECT_THROW(BootstrapMean({}), std::invalid_argument);
  EXPECT_THROW(PairedBootstrapDelta({1.0, 2.0}, {1.0}), std::invalid_argument);
  BootstrapOptions bad;
  bad.level = 1.0;
  EXPECT_THROW(BootstrapMean({1.0}, bad), std::invalid_argument);
  bad.level = 0.95;
  bad.resamples = 0;
  EXPECT_THROW(BootstrapMean({1.0}, bad), std::invalid_argument);
}

}  // namespace
}  // namespace g2dp
