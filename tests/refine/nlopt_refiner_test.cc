// The nlopt refiner on the same problems as ipopt: SLSQP avoids a static obstacle feasibly and
// returns the sample when nothing needs fixing; the penalty form reports its violation; infeasible
// bounds return the input with kFailed.
#include "refine/nlopt_refiner.h"

#include <gtest/gtest.h>

#include "tests/refine/refine_test_util.h"

namespace g2dp {
namespace {

using testing::AddStaticObstacle;
using testing::MakeStraightScene;
using testing::RequestOf;

TEST(NloptRefinerTest, NothingToFixReturnsTheSample) {
  auto scene = MakeStraightScene(8.0);
  NloptRefinerOptions options;
  options.max_time_ms = 20000.0;
  NloptRefiner refiner(options);
  const RefineResult result = refiner.Refine(RequestOf(*scene));
  ASSERT_TRUE(result.summary.ok()) << result.summary.BriefReport();
  ASSERT_EQ(result.trajectory.size(), scene->sample.size());
  for (int k = 0; k < scene->sample.size(); ++k) {
    EXPECT_LT((result.trajectory.poses[k].position() - scene->sample.poses[k].position()).norm(),
              0.05);
  }
  // It stops at once: J ~ 0 at the sample, where only the absolute tolerance can trigger (the
  // relative ones alone ran SLSQP to its 300-evaluation budget).
  EXPECT_LE(result.summary.iterations, 30) << result.summary.BriefReport();
}

TEST(NloptRefinerTest, SlsqpAvoidsAStaticObstacleOnThePath) {
  auto scene = MakeStraightScene(8.0);
  AddStaticObstacle(scene.get(), 15.0, 0.4);
  const auto obstacles = testing::EgoFrameObstacles(*scene);
  NloptRefinerOptions options;
  options.max_time_ms = 20000.0;  // generous: CI machines may be loaded
  options.max_eval = 2000;
  NloptRefiner refiner(options);
  const RefineResult result = refiner.Refine(RequestOf(*scene));
  ASSERT_TRUE(result.summary.ok()) << result.summary.BriefReport();
  EXPECT_FALSE(result.summary.returned_input);
  const Trajectory ego = result.trajectory.InFrame(scene->input.ego.pose);
  EXPECT_GT(MinClearance(ego, scene->vehicle, obstacles), 0.0);
  EXPECT_LT(result.summary.constraint_violation, 1e-4);
  EXPECT_LT(testing::MaxAbsAccel(result.trajectory), 5.5);
}

TEST(NloptRefinerTest, CurvatureScalingReachesTheSameOptimumInFewerEvaluations) {
  auto scene = MakeStraightScene(8.0);
  AddStaticObstacle(scene.get(), 15.0, 0.4);
  NloptRefinerOptions options;
  options.max_time_ms = 20000.0;  // generous: CI machines may be loaded
  options.max_eval = 2000;
  const RefineResult defaults = NloptRefiner(options).Refine(RequestOf(*scene));
  options.ftol_rel = options.xtol_rel = 1e-7;  // both to the optimum
  const RefineResult scaled = NloptRefiner(options).Refine(RequestOf(*scene));
  options.scale_controls = false;
  const RefineResult plain = NloptRefiner(options).Refine(RequestOf(*scene));
  ASSERT_TRUE(scaled.summary.ok()) << scaled.summary.BriefReport();
  ASSERT_TRUE(plain.summary.ok()) << plain.summary.BriefReport();
  // refine_bench: 34 evaluations against 120, both at J = 79.59.
  EXPECT_LE(2 * scaled.summary.iterations, plain.summary.iterations)
      << scaled.summary.BriefReport() << " / " << plain.summary.BriefReport();
  EXPECT_NEAR(scaled.summary.objective_after, plain.summary.objective_after,
              1e-3 * plain.summary.objective_after);
  // The default tolerances (1e-4) stop earlier, within 0.1% of that optimum.
  ASSERT_TRUE(defaults.summary.ok()) << defaults.summary.BriefReport();
  EXPECT_LT(defaults.summary.iterations, scaled.summary.iterations);
  EXPECT_NEAR(defaults.summary.objective_after, plain.summary.objective_after,
              1e-3 * plain.summary.objective_after);
}

TEST(NloptRefinerTest, PenaltyFormEitherSatisfiesTheRowsOrSaysSo) {
  auto scene = MakeStraightScene(8.0);
  AddStaticObstacle(scene.get(), 15.0, 0.4);
  NloptRefinerOptions options;
  options.algorithm = "lbfgs_penalty";
  options.max_time_ms = 3000.0;
  options.max_eval = 4000;
  NloptRefiner refiner(options);
  const RefineResult result = refiner.Refine(RequestOf(*scene));
  if (result.summary.returned_input) {
    EXPECT_EQ(result.summary.status, RefineStatus::kFailed);
    EXPECT_GT(result.summary.constraint_violation, options.nlp.feasibility_tol);
  } else {
    EXPECT_LE(result.summary.constraint_violation, options.nlp.feasibility_tol);
    const Trajectory ego = result.trajectory.InFrame(scene->input.ego.pose);
    EXPECT_GT(MinClearance(ego, scene->vehicle, testing::EgoFrameObstacles(*scene)), 0.0);
  }
}

TEST(NloptRefinerTest, InfeasibleBoundsReturnTheInputWithFailure) {
  auto scene = MakeStraightScene(2.0);
  NloptRefinerOptions options;
  options.nlp.min_speed = 10.0;
  options.nlp.max_speed = 20.0;
  NloptRefiner refiner(options);
  const RefineResult result = refiner.Refine(RequestOf(*scene));
  EXPECT_EQ(result.summary.status, RefineStatus::kFailed) << result.summary.BriefReport();
  EXPECT_TRUE(result.summary.returned_input);
  ASSERT_EQ(result.trajectory.size(), scene->sample.size());
  EXPECT_EQ(result.trajectory.poses.back().x, scene->sample.poses.back().x);
}

TEST(NloptRefinerTest, UnknownAlgorithmThrowsAtConstruction) {
  NloptRefinerOptions options;
  options.algorithm = "cobyla";
  EXPECT_THROW(NloptRefiner{options}, std::invalid_argument);
}

}  // namespace
}  // namespace g2dp
