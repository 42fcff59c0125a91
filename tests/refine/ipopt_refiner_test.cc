// The ipopt refiner: the sample comes back when nothing needs fixing, a static obstacle on the
// path is avoided with a feasible trajectory, infeasible bounds return the input with kFailed,
// the budget is respected, an ipopt.opt in the working directory is ignored, and Ipopt's
// derivative checker passes (and catches a wrong gradient).
#include "refine/ipopt_refiner.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "tests/refine/refine_test_util.h"

namespace g2dp {
namespace {

using testing::AddStaticObstacle;
using testing::MakeStraightScene;
using testing::RequestOf;

double MaxPoseError(const Trajectory& a, const Trajectory& b) {
  double worst = 0.0;
  for (int k = 0; k < std::min(a.size(), b.size()); ++k) {
    worst = std::max(worst, (a.poses[k].position() - b.poses[k].position()).norm());
  }
  return worst;
}

TEST(IpoptRefinerTest, NothingToFixReturnsTheSample) {
  auto scene = MakeStraightScene(8.0);
  IpoptRefinerOptions options;
  options.max_time_ms = 20000.0;
  IpoptRefiner refiner(options);
  const RefineResult result = refiner.Refine(RequestOf(*scene));
  ASSERT_EQ(result.summary.status, RefineStatus::kSuccess) << result.summary.BriefReport();
  EXPECT_FALSE(result.summary.returned_input);
  ASSERT_EQ(result.trajectory.size(), scene->sample.size());
  EXPECT_LT(MaxPoseError(result.trajectory, scene->sample), 0.05);
  EXPECT_LT(result.summary.constraint_violation, 1e-4);
  EXPECT_LE(result.summary.objective_after, result.summary.objective_before + 1e-6);
}

TEST(IpoptRefinerTest, AvoidsAStaticObstacleOnThePath) {
  auto scene = MakeStraightScene(8.0);
  AddStaticObstacle(scene.get(), 15.0, 0.4);
  const auto obstacles = testing::EgoFrameObstacles(*scene);
  ASSERT_LT(MinClearance(scene->sample.InFrame(scene->input.ego.pose), scene->vehicle, obstacles),
            0.0);
  IpoptRefinerOptions options;
  options.max_time_ms = 20000.0;  // generous: CI machines may be loaded
  IpoptRefiner refiner(options);
  const RefineResult result = refiner.Refine(RequestOf(*scene));
  ASSERT_TRUE(result.summary.ok()) << result.summary.BriefReport();
  EXPECT_FALSE(result.summary.returned_input);
  const Trajectory ego = result.trajectory.InFrame(scene->input.ego.pose);
  EXPECT_GT(MinClearance(ego, scene->vehicle, obstacles), 0.0);
  EXPECT_LT(result.summary.constraint_violation, 1e-4);
  // The infeasible warm start does not crawl: 42 iterations with slacks started at the bounds
  // (bound_push 1e-6), 14 with the default 0.1.
  EXPECT_LE(result.summary.iterations, 25) << result.summary.BriefReport();
  EXPECT_LT(testing::MaxAbsAccel(result.trajectory), 5.5);
  for (double v : result.trajectory.Speeds()) EXPECT_GT(v, -0.05);
  EXPECT_NEAR(result.trajectory.poses[0].x, scene->input.ego.pose.x, 1e-9);
  EXPECT_NEAR(result.trajectory.poses[0].y, scene->input.ego.pose.y, 1e-9);
}

TEST(IpoptRefinerTest, WarmStartFromThePreviousResultReachesTheSameSolutionFaster) {
  auto scene = MakeStraightScene(8.0);
  AddStaticObstacle(scene.get(), 15.0, 0.4);
  IpoptRefinerOptions options;
  options.max_time_ms = 20000.0;  // generous: CI machines may be loaded
  IpoptRefiner refiner(options);
  const RefineResult first = refiner.Refine(RequestOf(*scene));
  ASSERT_TRUE(first.summary.ok()) << first.summary.BriefReport();
  EXPECT_EQ(first.summary.warm_start, "sample");
  // The same planning step again, with the first result as the previous one.
  RefineRequest request = RequestOf(*scene);
  request.previous = &first.trajectory;
  const RefineResult second = refiner.Refine(request);
  ASSERT_TRUE(second.summary.ok()) << second.summary.BriefReport();
  EXPECT_EQ(second.summary.warm_start, "previous");
  EXPECT_NE(second.summary.BriefReport().find("from previous"), std::string::npos);
  // It starts next to the first solution (its controls recovered from poses, rolled out).
  EXPECT_NEAR(second.summary.objective_before, first.summary.objective_after,
              0.05 * first.summary.objective_after);
  EXPECT_LE(2 * second.summary.iterations, first.summary.iterations)
      << first.summary.BriefReport() << " / " << second.summary.BriefReport();
  EXPECT_NEAR(second.summary.objective_after, first.summary.objective_after,
              1e-3 * first.summary.objective_after);
  EXPECT_LT(MaxPoseError(second.trajectory, first.trajectory), 0.05);
  // Switched off, the previous result is ignored.
  options.nlp.warm_start_previous = false;
  const RefineResult cold = IpoptRefiner(options).Refine(request);
  EXPECT_EQ(cold.summary.warm_start, "sample");
  EXPECT_EQ(cold.summary.iterations, first.summary.iterations);
}

TEST(IpoptRefinerTest, EnergyTermAloneMovesThePathAway) {
  auto scene = MakeStraightScene(8.0);
  AddStaticObstacle(scene.get(), 15.0, 0.4);
  const auto obstacles = testing::EgoFrameObstacles(*scene);
  WeightedSum energy;
  energy.Add(std::make_unique<testing::TestClearanceEnergy>(
                 std::vector<Vec2>{obstacles[0].boxes[0].center}, 4.0,
                 scene->vehicle.rear_axle_to_center()),
             50.0);
  RefineRequest request = RequestOf(*scene);
  request.energy = &energy;
  IpoptRefinerOptions options;
  options.nlp.clearance = false;
  options.max_time_ms = 20000.0;  // generous: CI machines may be loaded
  IpoptRefiner refiner(options);
  const RefineResult result = refiner.Refine(request);
  ASSERT_TRUE(result.summary.ok()) << result.summary.BriefReport();
  const Trajectory ego = result.trajectory.InFrame(scene->input.ego.pose);
  EXPECT_GT(MinClearance(ego, scene->vehicle, obstacles), 0.0);
  EXPECT_NE(result.summary.energy_breakdown.find("test_clearance="), std::string::npos);
}

TEST(IpoptRefinerTest, InfeasibleBoundsReturnTheInputWithFailure) {
  auto scene = MakeStraightScene(2.0);
  IpoptRefinerOptions options;
  options.nlp.min_speed = 10.0;  // v_1 <= 2 + 0.1 * 3 < 10
  options.nlp.max_speed = 20.0;
  options.max_time_ms = 20000.0;  // generous: CI machines may be loaded
  IpoptRefiner refiner(options);
  const RefineResult result = refiner.Refine(RequestOf(*scene));
  EXPECT_EQ(result.summary.status, RefineStatus::kFailed) << result.summary.BriefReport();
  EXPECT_TRUE(result.summary.returned_input);
  EXPECT_FALSE(result.summary.fallback_reason.empty());
  EXPECT_FALSE(result.summary.ok());
  ASSERT_EQ(result.trajectory.size(), scene->sample.size());
  EXPECT_EQ(MaxPoseError(result.trajectory, scene->sample), 0.0);
}

TEST(IpoptRefinerTest, IterationBudgetIsRespected) {
  auto scene = MakeStraightScene(8.0);
  AddStaticObstacle(scene.get(), 15.0, 0.4);
  IpoptRefinerOptions options;
  options.max_iter = 2;
  options.max_time_ms = 20000.0;
  IpoptRefiner refiner(options);
  const RefineResult result = refiner.Refine(RequestOf(*scene));
  EXPECT_LE(result.summary.iterations, 2);
  EXPECT_TRUE(result.summary.status == RefineStatus::kBudgetExceeded ||
              result.summary.status == RefineStatus::kFailed)
      << result.summary.BriefReport();
  EXPECT_EQ(result.summary.solver_status, "Maximum_Iterations_Exceeded");
}

TEST(IpoptRefinerTest, AnIpoptOptFileInTheWorkingDirectoryIsIgnored) {
  namespace fs = std::filesystem;
  const fs::path previous = fs::current_path();
  const fs::path dir = fs::temp_directory_path() / ("g2dp_ipopt_opt_" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "ipopt.opt") << "max_iter 1\n";
  fs::current_path(dir);
  auto scene = MakeStraightScene(8.0);
  AddStaticObstacle(scene.get(), 15.0, 0.4);
  IpoptRefinerOptions options;
  options.max_time_ms = 20000.0;
  const RefineResult result = IpoptRefiner(options).Refine(RequestOf(*scene));
  fs::current_path(previous);
  fs::remove_all(dir);
  EXPECT_GT(result.summary.iterations, 1) << result.summary.BriefReport();
  EXPECT_EQ(result.summary.status, RefineStatus::kSuccess) << result.summary.BriefReport();
}

TEST(IpoptRefinerTest, InvalidRequestIsReportedNotThrown) {
  IpoptRefiner refiner(IpoptRefinerOptions{});
  auto scene = MakeStraightScene(8.0);
  scene->sample.poses.resize(1);
  const RefineResult result = refiner.Refine(RequestOf(*scene));
  EXPECT_EQ(result.summary.status, RefineStatus::kInvalidInput);
  EXPECT_TRUE(result.summary.returned_input);
}

TEST(IpoptRefinerTest, DerivativeCheckerPassesOnTheNlp) {
  auto scene = MakeStraightScene(6.0);
  AddStaticObstacle(scene.get(), 12.0, 0.8);
  scene->input.ego.ax = 0.3;
  WeightedSum energy;
  energy.Add(std::make_unique<testing::TestClearanceEnergy>(std::vector<Vec2>{Vec2(12.0, 0.8)}, 4.0,
                                                            1.461),
             1.0);
  RefineRequest request = RequestOf(*scene);
  request.energy = &energy;
  IpoptRefinerOptions options;
  options.derivative_test = "first-order";
  // Forward differences err by ~w_h h on the heading entries (curvature 2 w_h = 60 with the
  // default w_h = 30), a few 1e-4 relative on the small ones; a wrong derivative is off by far
  // more (the test below: 50 %).
  options.derivative_test_tol = 1e-3;
  options.max_iter = 0;
  IpoptRefiner refiner(options);
  const RefineResult result = refiner.Refine(request);
  EXPECT_EQ(result.summary.derivative_check_errors, 0) << result.summary.BriefReport();
}

TEST(IpoptRefinerTest, DerivativeCheckerCatchesAWrongGradient) {
  auto scene = MakeStraightScene(6.0);
  WeightedSum energy;
  energy.Add(std::make_unique<testing::WrongGradientEnergy>(), 1.0);
  RefineRequest request = RequestOf(*scene);
  request.energy = &energy;
  IpoptRefinerOptions options;
  options.derivative_test = "first-order";
  options.max_iter = 0;
  IpoptRefiner refiner(options);
  const RefineResult result = refiner.Refine(request);
  EXPECT_GT(result.summary.derivative_check_errors, 0);
}

TEST(IpoptRefinerTest, BadOptionsThrowAtConstruction) {
  IpoptRefinerOptions options;
  options.derivative_test = "second-order";
  EXPECT_THROW(IpoptRefiner{options}, std::invalid_argument);
  options.derivative_test = "none";
  options.mumps_pivot_order = 9;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("mumps_pivot_order"), std::string::npos) << error;
  EXPECT_THROW(IpoptRefiner{options}, std::invalid_argument);
}

}  // namespace
}  // namespace g2dp
