// SmoothPlanPoses: known answers, the optimality of its result, and its effect on a plan whose
// speed jumps at every 5-pose token boundary.
#include "diffusion/plan_smoothing.h"

#include <gtest/gtest.h>

#include <cmath>

#include "diffusion/diffusion_planner.h"

namespace g2dp {
namespace {

// The penalised objective of plan_smoothing.h for column c.
double Objective(const EgoCentricStates& q, const EgoCentricStates& p, double lambda, int c) {
  double j = 0.0;
  for (Eigen::Index k = 1; k < q.rows(); ++k) j += std::pow(q(k, c) - p(k, c), 2);
  for (Eigen::Index k = 1; k + 1 < q.rows(); ++k) {
    j += lambda * std::pow(q(k + 1, c) - 2.0 * q(k, c) + q(k - 1, c), 2);
  }
  return j;
}

// 31 poses stepping 0.5 m along x per pose, 0.1 m along y, heading constant.
EgoCentricStates ConstantVelocityPlan() {
  EgoCentricStates s(31, 4);
  for (int k = 0; k < 31; ++k) s.row(k) << 0.5 * k, 0.1 * k, 0.98, 0.2;
  return s;
}

// Poses 1-5, 6-10, ... of a token share their position, 0.5 m ahead of the token before: the
// shape a collapsed token read-out gives on recorded scenes.
EgoCentricStates StaircasePlan() {
  EgoCentricStates s(31, 4);
  for (int k = 0; k < 31; ++k) s.row(k) << 0.5 * ((k + 4) / 5), 0.0, 1.0, 0.0;
  return s;
}

double LargestSecondDifference(const EgoCentricStates& s) {
  double largest = 0.0;
  for (Eigen::Index k = 1; k + 1 < s.rows(); ++k) {
    largest = std::max(largest, std::hypot(s(k + 1, 0) - 2.0 * s(k, 0) + s(k - 1, 0),
                                           s(k + 1, 1) - 2.0 * s(k, 1) + s(k - 1, 1)));
  }
  return largest;
}

TEST(SmoothPlanPosesTest, AConstantVelocityPlanStaysAsItIs) {
  const EgoCentricStates plan = ConstantVelocityPlan();
  EgoCentricStates smoothed = plan;
  SmoothPlanPoses(&smoothed, 10.0);
  for (int k = 0; k < 31; ++k) {
    EXPECT_NEAR(smoothed(k, 0), plan(k, 0), 1e-9) << k;
    EXPECT_NEAR(smoothed(k, 1), plan(k, 1), 1e-9) << k;
  }
  EXPECT_NEAR(std::hypot(smoothed(30, 2), smoothed(30, 3)), 1.0, 1e-12);
}

TEST(SmoothPlanPosesTest, ZeroLambdaLeavesThePlan) {
  const EgoCentricStates plan = StaircasePlan();
  EgoCentricStates same = plan;
  SmoothPlanPoses(&same, 0.0);
  EXPECT_EQ(same, plan);
}

// Every free coordinate is at a stationary point of the objective (central differences), and
// moving it either way raises the objective: the result is its minimum.
TEST(SmoothPlanPosesTest, TheResultMinimisesThePenalisedObjective) {
  EgoCentricStates plan = StaircasePlan();
  for (int k = 1; k < 31; ++k) plan(k, 1) = 0.3 * std::sin(1.7 * k);  // lateral wiggle
  EgoCentricStates q = plan;
  SmoothPlanPoses(&q, 10.0);
  EXPECT_EQ(q.row(0), plan.row(0));
  const double h = 1e-4;
  for (int c = 0; c < 2; ++c) {
    const double at = Objective(q, plan, 10.0, c);
    for (int k = 1; k < 31; ++k) {
      EgoCentricStates up = q, down = q;
      up(k, c) += h;
      down(k, c) -= h;
      const double jp = Objective(up, plan, 10.0, c), jm = Objective(down, plan, 10.0, c);
      EXPECT_NEAR((jp - jm) / (2.0 * h), 0.0, 1e-6) << "pose " << k << " column " << c;
      EXPECT_GT(jp, at);
      EXPECT_GT(jm, at);
    }
  }
}

TEST(SmoothPlanPosesTest, TheTokenStaircaseLosesItsSpeedJumps) {
  const EgoCentricStates plan = StaircasePlan();
  EgoCentricStates q = plan;
  SmoothPlanPoses(&q, 10.0);
  EXPECT_NEAR(LargestSecondDifference(plan), 0.5, 1e-12);
  EXPECT_LT(LargestSecondDifference(q), 0.1 * LargestSecondDifference(plan));
  for (int k = 1; k < 31; ++k) {
    EXPECT_GT(q(k, 0), q(k - 1, 0)) << "pose " << k << " moves forward";
    EXPECT_LT(std::abs(q(k, 0) - plan(k, 0)), 0.5) << k;  // within one token step
  }
  EXPECT_NEAR(q(30, 0), 3.0, 0.3);  // the plan still ends where the sample does
}

TEST(SmoothPlanPosesTest, ANegativeLambdaIsRejectedByName) {
  DiffusionPlannerOptions options;
  options.plan_smoothing = -1.0;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("plan_smoothing must be >= 0"), std::string::npos) << error;
  options.plan_smoothing = std::nan("");
  EXPECT_FALSE(options.IsValid(&error));
}

}  // namespace
}  // namespace g2dp
