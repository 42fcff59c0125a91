// The shared trajectory NLP: layout, exact derivatives against finite differences, dynamics
// consistency with the bicycle rollout, per-iterate caching, disc covers.
#include "refine/trajectory_nlp.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/refine/refine_test_util.h"

namespace g2dp {
namespace {

using testing::AddStaticObstacle;
using testing::MakeStraightScene;
using testing::RequestOf;

TEST(NlpLayoutTest, OffsetsPartitionVariablesAndRows) {
  const NlpLayout l = NlpLayout::Make(31, 7);
  EXPECT_EQ(l.num_variables, 31 * 4 + 30 * 2);
  EXPECT_EQ(l.V(30), 31 * 4 - 1);
  EXPECT_EQ(l.A(0), 31 * 4);
  EXPECT_EQ(l.Kappa(29), l.num_variables - 1);
  EXPECT_EQ(l.jerk_offset, 120);
  EXPECT_EQ(l.clearance_offset, 120 + 90);
  EXPECT_EQ(l.num_constraints, 120 + 90 + 7);
}

TEST(DiscCoverTest, DiscsContainTheBoxCorners) {
  const DiscCover cover = CoverBox(5.176, 2.297, 3);
  ASSERT_EQ(cover.offsets.size(), 3u);
  const OrientedBox box{Vec2::Zero(), 0.0, 5.176, 2.297};
  for (const Vec2& corner : box.Corners()) {
    double best = 1e9;
    for (double o : cover.offsets) best = std::min(best, (corner - Vec2(o, 0.0)).norm());
    EXPECT_LE(best, cover.radius + 1e-9);
  }
  EXPECT_EQ(CoverBox(0.7, 0.7, 3).offsets.size(), 1u);
}

TEST(ClearanceRowsTest, OnlyDiscPairsWithinTheActivationGapBecomeRows) {
  // A car 8 m ahead (centre to ego rear axle 8 + 1.461 m, same heading): every pose's box is
  // within 5 m, but only the pairs near the gap between the ego's front and the car's rear are.
  auto scene = MakeStraightScene(0.0);
  AddStaticObstacle(scene.get(), 8.0, 0.0);
  const std::vector<PredictedObstacle> obstacles = testing::EgoFrameObstacles(*scene);
  const Trajectory reference = scene->sample.InFrame(scene->input.ego.pose);
  ClearanceOptions options;
  const std::vector<ClearanceRow> rows =
      BuildClearanceRows(reference, scene->vehicle, obstacles, options);
  const int poses = reference.size() - 1;
  ASSERT_GT(rows.size(), 0u);
  EXPECT_LT(rows.size(), static_cast<size_t>(9 * poses));  // some pairs dropped ...
  bool closest_pair = false;
  double front_offset = -1e9;
  for (const ClearanceRow& row : rows) front_offset = std::max(front_offset, row.ego_offset);
  for (const ClearanceRow& row : rows) {
    const Pose2& pose = reference.poses[row.pose];
    const double gap =
        std::sqrt(ClearanceValue(row, pose, nullptr) + row.min_distance * row.min_distance) -
        row.min_distance;
    EXPECT_LT(gap, options.activation);
    // ... and the ego's front disc against the car's rear disc (the binding pair) is kept.
    if (row.pose == 1 && row.ego_offset == front_offset && row.obstacle_center.x() < 8.0) {
      closest_pair = true;
    }
  }
  EXPECT_TRUE(closest_pair);
  options.activation = 100.0;  // every pair of every pose
  EXPECT_EQ(BuildClearanceRows(reference, scene->vehicle, obstacles, options).size(),
            static_cast<size_t>(9 * poses));
}

TEST(TrajectoryNlpTest, PreviousResultIsRetimedToTheSamplesPoses) {
  auto scene = MakeStraightScene(5.0);
  RefineRequest request = RequestOf(*scene);
  // The previous result started one step (0.1 s) earlier, 0.5 m behind, along the same line.
  Trajectory previous = scene->sample;
  previous.start_time = scene->sample.start_time - 0.1;
  for (Pose2& p : previous.poses) p = AdvanceAlongHeading(p, -0.5);
  request.previous = &previous;
  TrajectoryNlpOptions options;
  const NlpScene nlp_scene = MakeNlpScene(request, options);
  ASSERT_EQ(nlp_scene.previous.size(), nlp_scene.reference.size());
  // Pose k of the retimed result is its pose k + 1; past its end it goes on at 5 m/s.
  for (int k = 0; k < nlp_scene.previous.size(); ++k) {
    EXPECT_NEAR(nlp_scene.previous.poses[k].x, 0.5 * k, 1e-9) << k;
    EXPECT_NEAR(nlp_scene.previous.poses[k].y, 0.0, 1e-9) << k;
  }
  options.warm_start_previous = false;
  EXPECT_TRUE(MakeNlpScene(request, options).previous.empty());
}

TEST(TrajectoryNlpTest, WarmStartKeepsTheLowerObjectiveOfSampleAndPrevious) {
  auto scene = MakeStraightScene(5.0);
  RefineRequest request = RequestOf(*scene);
  TrajectoryNlpOptions options;
  {
    TrajectoryNlp nlp(options, MakeNlpScene(request, options));
    EXPECT_STREQ(nlp.warm_start(), "sample");  // no previous result
  }
  // A previous result that swerves 3 m to the left: worse than the (exact) sample.
  Trajectory swerve = scene->sample;
  for (int k = 0; k < swerve.size(); ++k) {
    const Pose2 p = swerve.poses[k];
    swerve.poses[k] = ToGlobal(scene->input.ego.pose,
                               Pose2{ToLocal(scene->input.ego.pose, p).x, 3.0 * k / 30.0, 0.1});
  }
  request.previous = &swerve;
  {
    TrajectoryNlp nlp(options, MakeNlpScene(request, options));
    EXPECT_STREQ(nlp.warm_start(), "sample");
  }
  // A jittery sample with the clean line as the previous result: the previous one wins, and its
  // rollout satisfies the dynamics exactly.
  Trajectory clean = scene->sample;
  for (int k = 1; k < scene->sample.size(); ++k) {
    scene->sample.poses[k].y += 0.05 * ((k % 2) ? 1.0 : -1.0);
  }
  request = RequestOf(*scene);
  request.previous = &clean;
  TrajectoryNlp nlp(options, MakeNlpScene(request, options));
  EXPECT_STREQ(nlp.warm_start(), "previous");
  ASSERT_TRUE(nlp.Evaluate(nlp.initial_guess().data()));
  for (int r = 0; r < 4 * nlp.layout().intervals(); ++r) {
    EXPECT_NEAR(nlp.constraints()[nlp.layout().dynamics_offset + r], 0.0, 1e-9);
  }
}

TEST(TrajectoryNlpTest, ControlCurvatureIsTheHessianDiagonalAtAZeroResidualSample) {
  // At an exactly feasible sample every residual of J is zero, so the Gauss-Newton diagonal is
  // the Hessian's: compare with second differences of J along each control, states rolled out.
  auto scene = MakeStraightScene(6.0);
  RefineRequest request = RequestOf(*scene);
  TrajectoryNlpOptions options;
  options.speed_weight = 0.3;
  TrajectoryNlp nlp(options, MakeNlpScene(request, options));
  std::vector<double> x = nlp.initial_guess();
  nlp.RolloutStates(x.data());
  ASSERT_TRUE(nlp.Evaluate(x.data()));
  ASSERT_LT(nlp.objective(), 1e-12);
  std::vector<double> sensitivity;
  nlp.StateSensitivity(&sensitivity);
  const std::vector<double> h = nlp.ControlCurvature(sensitivity);
  const int offset = nlp.layout().control_offset;
  auto objective_at = [&](int j, double step) {
    std::vector<double> y = x;
    y[offset + j] += step;
    nlp.RolloutStates(y.data());
    EXPECT_TRUE(nlp.Evaluate(y.data()));
    return nlp.objective();
  };
  for (int j : {0, 1, 10, 31, 57, 58, 59}) {
    const double step = 1e-4;
    const double second =
        (objective_at(j, step) - 2.0 * 0.0 + objective_at(j, -step)) / (step * step);  // J(u0) = 0
    EXPECT_NEAR(h[j], second, 1e-3 * second) << "control " << j;
  }
}

TEST(TrajectoryNlpTest, GradientAndJacobianMatchFiniteDifferences) {
  auto scene = MakeStraightScene(6.0);
  AddStaticObstacle(scene.get(), 12.0, 0.8);
  scene->input.ego.ax = 0.3;
  scene->input.ego.steering_angle = 0.02;
  WeightedSum energy;
  energy.Add(std::make_unique<testing::TestClearanceEnergy>(std::vector<Vec2>{Vec2(12.0, 0.8)}, 4.0,
                                                            1.461),
             0.7);
  RefineRequest request = RequestOf(*scene);
  request.energy = &energy;
  TrajectoryNlpOptions options;
  options.speed_weight = 0.3;
  TrajectoryNlp nlp(options, MakeNlpScene(request, options));
  ASSERT_GT(nlp.layout().num_clearance, 0);

  std::vector<double> x = nlp.initial_guess();
  for (size_t i = 0; i < x.size(); ++i) x[i] += 0.01 * std::sin(1.7 * i);  // off the sample
  ASSERT_TRUE(nlp.Evaluate(x.data()));
  const std::vector<double> grad = nlp.gradient();
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  std::vector<double> jac(static_cast<size_t>(n) * m, 0.0);
  for (int e = 0; e < nlp.jacobian_nonzeros(); ++e) {
    jac[static_cast<size_t>(nlp.jacobian_rows()[e]) * n + nlp.jacobian_cols()[e]] +=
        nlp.jacobian_values()[e];
  }
  const double h = 1e-6;
  for (int j = 0; j < n; ++j) {
    std::vector<double> xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    ASSERT_TRUE(nlp.Evaluate(xp.data()));
    const double fp = nlp.objective();
    const std::vector<double> gp = nlp.constraints();
    ASSERT_TRUE(nlp.Evaluate(xm.data()));
    const double fm = nlp.objective();
    const std::vector<double> gm = nlp.constraints();
    EXPECT_NEAR(grad[j], (fp - fm) / (2 * h), 1e-4 * (1.0 + std::abs(grad[j]))) << "var " << j;
    for (int r = 0; r < m; ++r) {
      const double fd = (gp[r] - gm[r]) / (2 * h);
      const double an = jac[static_cast<size_t>(r) * n + j];
      ASSERT_NEAR(an, fd, 1e-5 * (1.0 + std::abs(fd))) << "row " << r << " var " << j;
    }
  }
}

TEST(TrajectoryNlpTest, HessianMatchesFiniteDifferencesOfTheLagrangianGradient) {
  auto scene = MakeStraightScene(6.0);
  AddStaticObstacle(scene.get(), 12.0, 0.8);
  scene->input.ego.ax = 0.3;
  scene->input.ego.steering_angle = 0.02;
  RefineRequest request = RequestOf(*scene);
  TrajectoryNlpOptions options;
  options.speed_weight = 0.3;
  TrajectoryNlp nlp(options, MakeNlpScene(request, options));
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  std::vector<double> x = nlp.initial_guess(), lambda(m);
  for (int i = 0; i < n; ++i) x[i] += 0.01 * std::sin(1.3 * i);
  for (int r = 0; r < m; ++r) lambda[r] = std::cos(0.7 * r);
  const double sigma = 0.8;
  // Lagrangian gradient sigma grad J + J_g' lambda at x.
  auto lagrangian_gradient = [&](const std::vector<double>& at) {
    EXPECT_TRUE(nlp.Evaluate(at.data()));
    std::vector<double> g(n);
    for (int j = 0; j < n; ++j) g[j] = sigma * nlp.gradient()[j];
    for (int e = 0; e < nlp.jacobian_nonzeros(); ++e) {
      g[nlp.jacobian_cols()[e]] += lambda[nlp.jacobian_rows()[e]] * nlp.jacobian_values()[e];
    }
    return g;
  };
  std::vector<double> values(nlp.hessian_nonzeros());
  nlp.EvaluateHessian(x.data(), sigma, lambda.data(), values.data());
  std::vector<double> dense(static_cast<size_t>(n) * n, 0.0);
  for (int e = 0; e < nlp.hessian_nonzeros(); ++e) {
    const int i = nlp.hessian_rows()[e], j = nlp.hessian_cols()[e];
    ASSERT_GE(i, j);
    dense[static_cast<size_t>(i) * n + j] += values[e];
    if (i != j) dense[static_cast<size_t>(j) * n + i] += values[e];
  }
  const double h = 1e-6;
  for (int j = 0; j < n; ++j) {
    std::vector<double> xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    const std::vector<double> gp = lagrangian_gradient(xp), gm = lagrangian_gradient(xm);
    for (int i = 0; i < n; ++i) {
      const double fd = (gp[i] - gm[i]) / (2 * h);
      ASSERT_NEAR(dense[static_cast<size_t>(i) * n + j], fd, 1e-4 * (1.0 + std::abs(fd)))
          << "entry " << i << ", " << j;
    }
  }
}

TEST(TrajectoryNlpTest, RolloutStatesAndControlsSatisfyTheDynamics) {
  auto scene = MakeStraightScene(5.0);
  const double accel = 0.8, curvature = 0.04;
  scene->sample = testing::RolloutSample(scene->input.ego.pose, 5.0, accel, curvature, 31, 0.1);
  scene->input.ego.ax = accel;
  scene->input.ego.steering_angle = std::atan(curvature * scene->vehicle.wheel_base);
  RefineRequest request = RequestOf(*scene);
  TrajectoryNlpOptions options;
  TrajectoryNlp nlp(options, MakeNlpScene(request, options));
  const NlpLayout& l = nlp.layout();
  std::vector<double> x = nlp.initial_guess();
  for (int k = 0; k < l.num_poses; ++k) x[l.V(k)] = 5.0 + accel * 0.1 * k;
  for (int k = 0; k < l.intervals(); ++k) {
    x[l.A(k)] = accel;
    x[l.Kappa(k)] = curvature;
  }
  ASSERT_TRUE(nlp.Evaluate(x.data()));
  EXPECT_LT(nlp.Violation(), 1e-9);
  ASSERT_FALSE(nlp.best_feasible().empty());
  // Pose 0 is the ego-frame origin; the reference came through the global frame.
  EXPECT_NEAR(nlp.scene().reference.poses[10].y, x[l.Y(10)], 1e-9);
}

TEST(TrajectoryNlpTest, EvaluationIsCachedPerIterate) {
  auto scene = MakeStraightScene(5.0);
  RefineRequest request = RequestOf(*scene);
  TrajectoryNlpOptions options;
  TrajectoryNlp nlp(options, MakeNlpScene(request, options));
  std::vector<double> x = nlp.initial_guess();
  ASSERT_TRUE(nlp.Evaluate(x.data()));
  ASSERT_TRUE(nlp.Evaluate(x.data()));
  EXPECT_EQ(nlp.evaluations(), 1);
  x[5] += 0.1;
  ASSERT_TRUE(nlp.Evaluate(x.data()));
  EXPECT_EQ(nlp.evaluations(), 2);
  ASSERT_TRUE(nlp.EvaluateNew(x.data()));
  EXPECT_EQ(nlp.evaluations(), 3);
}

TEST(TrajectoryNlpTest, NonFiniteEnergyFailsTheEvaluation) {
  auto scene = MakeStraightScene(5.0);
  WeightedSum energy;
  energy.Add(
      std::make_unique<testing::TestClearanceEnergy>(std::vector<Vec2>{Vec2(5.0, 0.0)}, 3.0, 1.461),
      1.0);
  RefineRequest request = RequestOf(*scene);
  request.energy = &energy;
  TrajectoryNlpOptions options;
  TrajectoryNlp nlp(options, MakeNlpScene(request, options));
  std::vector<double> x = nlp.initial_guess();
  x[nlp.layout().X(3)] = NAN;
  EXPECT_FALSE(nlp.Evaluate(x.data()));
}

TEST(TrajectoryNlpOptionsTest, InvalidBoundsAreRejected) {
  TrajectoryNlpOptions options;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error));
  options.min_speed = 5.0;
  options.max_speed = 1.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("min_speed"), std::string::npos);
}

}  // namespace
}  // namespace g2dp
