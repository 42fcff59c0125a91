// Trajectory kinematics, interpolation, resampling and frame round trips.
#include "core/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>

namespace g2dp {
namespace {

// Straight motion along `heading` with x(t) = v0 t + a t^2 / 2.
Trajectory Straight(double heading, double v0, double accel, int n, double dt = 0.1) {
  Trajectory t;
  t.dt = dt;
  for (int k = 0; k < n; ++k) {
    const double time = k * dt;
    const double s = v0 * time + 0.5 * accel * time * time;
    t.poses.push_back({1.0 + s * std::cos(heading), -2.0 + s * std::sin(heading), heading});
  }
  return t;
}

TEST(TrajectoryTest, ConstantSpeedKinematics) {
  const Trajectory t = Straight(0.3, 10.0, 0.0, 31);
  EXPECT_NEAR(t.duration(), 3.0, 1e-12);
  for (double v : t.Speeds()) EXPECT_NEAR(v, 10.0, 1e-9);
  for (double a : t.Accelerations()) EXPECT_NEAR(a, 0.0, 1e-6);
  for (double w : t.YawRates()) EXPECT_NEAR(w, 0.0, 1e-12);
}

TEST(TrajectoryTest, ConstantAccelerationInterior) {
  const Trajectory t = Straight(-1.0, 2.0, 1.5, 31);
  const std::vector<double> v = t.Speeds();
  const std::vector<double> a = t.Accelerations();
  const std::vector<double> j = t.Jerks();
  ASSERT_EQ(v.size(), 31u);
  for (int k = 1; k < 30; ++k) EXPECT_NEAR(v[k], 2.0 + 1.5 * 0.1 * k, 1e-9);
  for (int k = 2; k < 29; ++k) EXPECT_NEAR(a[k], 1.5, 1e-6);
  for (int k = 3; k < 28; ++k) EXPECT_NEAR(j[k], 0.0, 1e-4);
}

TEST(TrajectoryTest, ReversingGivesNegativeSpeed) {
  Trajectory t = Straight(0.0, 3.0, 0.0, 5);
  for (Pose2& p : t.poses) p.heading = kPi;  // facing -x while moving +x
  for (double v : t.Speeds()) EXPECT_NEAR(v, -3.0, 1e-9);
}

TEST(TrajectoryTest, YawRateOnCircleAcrossWrap) {
  Trajectory t;
  const double omega = 0.5;
  for (int k = 0; k < 40; ++k) {
    const double h = WrapAngle(3.0 + omega * 0.1 * k);  // crosses +pi
    t.poses.push_back({std::cos(h), std::sin(h), h});
  }
  for (double w : t.YawRates()) EXPECT_NEAR(w, omega, 1e-9);
}

TEST(TrajectoryTest, ShortTrajectories) {
  Trajectory one;
  one.poses = {{1, 2, 0}};
  EXPECT_EQ(one.Speeds(), std::vector<double>({0.0}));
  EXPECT_TRUE(Trajectory().Speeds().empty());
  EXPECT_DOUBLE_EQ(Trajectory().duration(), 0.0);
}

TEST(TrajectoryTest, PoseAtTimeInterpolatesAndClamps) {
  Trajectory t;
  t.dt = 0.5;
  t.start_time = 2.0;
  t.poses = {{0, 0, 3.0}, {2, 4, -3.0}, {4, 4, -3.0}};
  const Pose2 mid = t.PoseAtTime(2.25);
  EXPECT_NEAR(mid.x, 1.0, 1e-12);
  EXPECT_NEAR(mid.y, 2.0, 1e-12);
  EXPECT_NEAR(std::abs(mid.heading), kPi, 1e-9);  // shortest way across +-pi
  EXPECT_NEAR(t.PoseAtTime(0.0).x, 0.0, 1e-12);
  EXPECT_NEAR(t.PoseAtTime(99.0).x, 4.0, 1e-12);
  EXPECT_NEAR(t.PoseAtTime(2.75).x, 3.0, 1e-12);
  EXPECT_NEAR(t.PoseAtTime(2.5).y, 4.0, 1e-12);
}

TEST(TrajectoryTest, Resampled) {
  const Trajectory t = Straight(0.2, 5.0, 1.0, 4);
  const Trajectory fine = t.Resampled(0.05);
  ASSERT_EQ(fine.size(), 7);
  EXPECT_DOUBLE_EQ(fine.dt, 0.05);
  EXPECT_NEAR(fine.duration(), t.duration(), 1e-12);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(fine.poses[2 * k].x, t.poses[k].x, 1e-12);
    EXPECT_NEAR(fine.poses[2 * k].y, t.poses[k].y, 1e-12);
  }
  EXPECT_EQ(t.Resampled(0.3).size(), 2);
  EXPECT_EQ(t.Resampled(0.2).size(), 2);  // 0.3 s holds one full 0.2 s step
}

TEST(TrajectoryTest, EgoCentricRoundTrip) {
  Trajectory t = Straight(0.7, 4.0, -0.5, 10);
  t.start_time = 1.2;
  const Pose2 origin = t.poses[0];
  const EgoCentricStates states = t.ToEgoCentric(origin);
  ASSERT_EQ(states.rows(), 10);
  EXPECT_NEAR(states(0, 0), 0.0, 1e-12);
  EXPECT_NEAR(states(0, 1), 0.0, 1e-12);
  EXPECT_NEAR(states(0, 2), 1.0, 1e-12);
  EXPECT_NEAR(states(0, 3), 0.0, 1e-12);
  EXPECT_NEAR(states(9, 1), 0.0, 1e-12);  // straight ahead stays on the local x axis
  EXPECT_GT(states(9, 0), 0.0);
  EgoCentricStates scaled = states;
  scaled.col(2) *= 3.0;  // (cos, sin) need not be unit
  scaled.col(3) *= 3.0;
  const Trajectory back = Trajectory::FromEgoCentric(scaled, origin, t.dt, t.start_time);
  ASSERT_EQ(back.size(), t.size());
  EXPECT_DOUBLE_EQ(back.start_time, 1.2);
  for (int k = 0; k < t.size(); ++k) {
    EXPECT_NEAR(back.poses[k].x, t.poses[k].x, 1e-12);
    EXPECT_NEAR(back.poses[k].y, t.poses[k].y, 1e-12);
    EXPECT_NEAR(WrapAngle(back.poses[k].heading - t.poses[k].heading), 0.0, 1e-12);
  }
}

TEST(TrajectoryTest, InFrameRoundTrip) {
  const Trajectory t = Straight(2.5, 3.0, 0.2, 8);
  const Pose2 origin{10.0, -5.0, -1.2};
  const Trajectory local = t.InFrame(origin);
  const Trajectory global = local.ToGlobalFrom(origin);
  EXPECT_DOUBLE_EQ(local.dt, t.dt);
  for (int k = 0; k < t.size(); ++k) {
    EXPECT_NEAR(local.poses[k].heading, WrapAngle(2.5 + 1.2), 1e-12);
    EXPECT_NEAR(global.poses[k].x, t.poses[k].x, 1e-12);
    EXPECT_NEAR(global.poses[k].y, t.poses[k].y, 1e-12);
    EXPECT_NEAR(WrapAngle(global.poses[k].heading - t.poses[k].heading), 0.0, 1e-12);
  }
  // Speeds do not depend on the frame.
  const std::vector<double> v0 = t.Speeds(), v1 = local.Speeds();
  for (size_t k = 0; k < v0.size(); ++k) EXPECT_NEAR(v0[k], v1[k], 1e-9);
}

}  // namespace
}  // namespace g2dp
