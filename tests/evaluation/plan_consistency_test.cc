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

TEST(PlanAccelerationTest, ConstantVelocityPlansHaveNone) {
  std::vector<Trajectory> plans;
  for (int k = 0; k < 5; ++k) plans.push_back(StraightPlan(0.1 * k, 1.0 * k, 0.5 * k));
  const PlanAcceleration accel = MeasurePlanAcceleration(LogOfPlans(plans));
  EXPECT_EQ(accel.calls, 5);
  EXPECT_NEAR(accel.median_mps2, 0.0, 1e-9);
  EXPECT_NEAR(accel.p90_mps2, 0.0, 1e-9);
}

TEST(PlanAccelerationTest, ASpeedJumpBetweenTwoPosesGivesItsAcceleration) {
  // Plan k steps 1 m per 0.1 s and then, from pose 11 on, 1 + 0.1 k m: a jump of 0.1 k m in one
  // step, 10 k m/s^2. A jump at pose 1 (the ego's pose 0 to pose 1) is left out.
  std::vector<Trajectory> plans;
  for (int k = 1; k <= 10; ++k) {
    Trajectory plan = StraightPlan(0.0, 0.0, 0.0);
    for (size_t j = 11; j < plan.poses.size(); ++j) plan.poses[j].x += 0.1 * k * (j - 10.0);
    plans.push_back(plan);
  }
  Trajectory first_step = StraightPlan(0.0, 0.0, 0.0);
  for (size_t j = 1; j < first_step.poses.size(); ++j) first_step.poses[j].x += 5.0;
  plans.push_back(first_step);
  const PlanAcceleration accel = MeasurePlanAcceleration(LogOfPlans(plans));
  ASSERT_EQ(accel.calls, 11);  // peaks 0, 10, 20, ..., 100 m/s^2
  EXPECT_NEAR(accel.median_mps2, 50.0, 1e-6);
  EXPECT_NEAR(accel.p90_mps2, 90.0, 1e-6);  // floor(0.9 * 10) = 9th of the sorted values
  EXPECT_EQ(MeasurePlanAcceleration(LogOfPlans({Trajectory{}})).calls, 0);
}

}  // namespace
}  // namespace g2dp
