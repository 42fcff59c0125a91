// MeasurePlanChange on hand-built logs with known answers.
#include "evaluation/plan_consistency.h"

#include <gtest/gtest.h>

namespace g2dp {
namespace {

// A plan from time t along +x at 10 m/s, starting at x0 and shifted laterally by y.
Trajectory StraightPlan(double t, double x0, double y) {
  Trajectory plan;
  plan.start_time = t;
  for (int k = 0; k <= 30; ++k) plan.poses.push_back({x0 + 1.0 * k, y, 0.0});
  return plan;
}

SimulationLog LogOfPlans(const std::vector<Trajectory>& plans) {
  SimulationLog log;
  for (const Trajectory& plan : plans) {
    SimulationStep step;
    step.plan = plan;
    log.steps.push_back(step);
  }
  return log;
}

TEST(PlanChangeTest, ConsistentPlansDoNotChange) {
  // Each call continues the previous plan: the positions at every common time agree.
  std::vector<Trajectory> plans;
  for (int k = 0; k < 10; ++k) plans.push_back(StraightPlan(0.1 * k, 1.0 * k, 0.0));
  const PlanChange change = MeasurePlanChange(LogOfPlans(plans), 1.0);
  EXPECT_EQ(change.pairs, 9);
  EXPECT_NEAR(change.median_m, 0.0, 1e-9);
  EXPECT_NEAR(change.p90_m, 0.0, 1e-9);
}

TEST(PlanChangeTest, LateralJumpsGiveTheirMedianAndP90) {
  // Lateral offsets 0, 1, 0, 3, 0, ...: the change between calls alternates 1, 1, 3, 3, ...
  std::vector<Trajectory> plans;
  const double offsets[] = {0.0, 1.0, 0.0, 3.0, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 0.0};
  for (int k = 0; k < 11; ++k) plans.push_back(StraightPlan(0.1 * k, 1.0 * k, offsets[k]));
  const PlanChange change = MeasurePlanChange(LogOfPlans(plans), 1.0);
  ASSERT_EQ(change.pairs, 10);  // d = 1 1 3 3 1 1 1 1 1 1
  EXPECT_NEAR(change.median_m, 1.0, 1e-9);
  EXPECT_NEAR(change.p90_m, 3.0, 1e-9);  // floor(0.9 * 9) = 8th of the sorted values
}

TEST(PlanChangeTest, PairsThatDoNotReachTheLookAheadAreSkipped) {
  std::vector<Trajectory> plans = {StraightPlan(0.0, 0.0, 0.0), StraightPlan(0.1, 1.0, 2.0)};
  EXPECT_EQ(MeasurePlanChange(LogOfPlans(plans), 2.9).pairs, 1);
  EXPECT_NEAR(MeasurePlanChange(LogOfPlans(plans), 2.9).median_m, 2.0, 1e-9);
  EXPECT_EQ(MeasurePlanChange(LogOfPlans(plans), 2.95).pairs, 0);  // plan 0 ends at 3.0 s
  plans[1] = Trajectory{};                                         // a call without a plan
  EXPECT_EQ(MeasurePlanChange(LogOfPlans(plans), 1.0).pairs, 0);
  EXPECT_EQ(MeasurePlanChange(SimulationLog{}, 1.0).median_m, 0.0);
}

}  // namespace
}  // namespace g2dp
