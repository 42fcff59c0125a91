#include "diffusion/noise_schedule.h"

#include <gtest/gtest.h>

#include <cmath>

namespace g2dp {
namespace {

TEST(NoiseScheduleTest, AlphaSquaredPlusSigmaSquaredIsOne) {
  NoiseSchedule schedule;
  for (double t = 1e-4; t <= 1.0; t += 0.0137) {
    const double a = schedule.Alpha(t), s = schedule.Sigma(t);
    EXPECT_NEAR(a * a + s * s, 1.0, 1e-12) << "t=" << t;
  }
}

TEST(NoiseScheduleTest, KnownValuesAtTheEnds) {
  NoiseSchedule schedule;
  // log alpha_1 = -(19.9) / 4 - 0.05 = -5.025.
  EXPECT_NEAR(schedule.LogAlpha(1.0), -5.025, 1e-12);
  EXPECT_NEAR(schedule.Lambda(1.0), -5.025, 1e-3);  // sigma_1 ~ 1
  EXPECT_NEAR(schedule.Lambda(1e-3), 4.56, 0.01);   // reference_planners.md 2.1
  EXPECT_NEAR(schedule.Beta(0.5), 0.1 + 0.5 * 19.9, 1e-12);
}

TEST(NoiseScheduleTest, LambdaIsStrictlyDecreasingAndInverts) {
  NoiseSchedule schedule;
  double previous = std::numeric_limits<double>::infinity();
  for (double t = 1e-4; t <= 1.0; t += 0.01) {
    const double lambda = schedule.Lambda(t);
    EXPECT_LT(lambda, previous);
    previous = lambda;
    EXPECT_NEAR(schedule.InverseLambda(lambda), t, 1e-9 * std::max(1.0, t)) << "t=" << t;
    EXPECT_NEAR(schedule.TimeOfLogAlpha(schedule.LogAlpha(t)), t, 1e-12);
  }
}

TEST(NoiseScheduleTest, LogSnrTimestepsMatchDiffusionPlanner) {
  NoiseSchedule schedule;
  const std::vector<double> expected = {1.0,  .899,  .786,  .653,   .493, .305,
                                        .141, .0536, .0181, .00499, .001};
  const std::vector<double> times = schedule.LogSnrTimesteps(10, 1.0, 1e-3);
  ASSERT_EQ(times.size(), expected.size());
  for (size_t i = 0; i < times.size(); ++i) {
    // Three significant digits, as the reference lists them.
    EXPECT_NEAR(times[i], expected[i], 0.0051 * expected[i]) << "i=" << i;
  }
  // Uniform in lambda.
  const double step = schedule.Lambda(times[1]) - schedule.Lambda(times[0]);
  for (size_t i = 1; i < times.size(); ++i) {
    EXPECT_NEAR(schedule.Lambda(times[i]) - schedule.Lambda(times[i - 1]), step, 1e-9);
  }
}

TEST(NoiseScheduleTest, RejectsBadOptions) {
  NoiseScheduleOptions options;
  options.beta_max = 0.05;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("beta_max"), std::string::npos);
  EXPECT_THROW(NoiseSchedule{options}, std::invalid_argument);
  EXPECT_THROW(NoiseSchedule().LogSnrTimesteps(0), std::invalid_argument);
}

}  // namespace
}  // namespace g2dp
