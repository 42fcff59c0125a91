// LQR tracker and kinematic bicycle: profile fits, branches, and closed-loop tracking of a
// straight line and a circle.
#include "evaluation/controller.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/evaluation/test_scenes.h"

namespace g2dp {
namespace {

// A reference along a straight line or a circle of radius `radius` (0: straight) at speed v,
// poses every 0.1 s from time 0 for `duration` s.
Trajectory Reference(double v, double radius, double duration) {
  Trajectory t;
  t.dt = 0.1;
  const int n = static_cast<int>(std::round(duration / t.dt));
  for (int k = 0; k <= n; ++k) {
    const double s = v * k * t.dt;
    if (radius == 0.0) {
      t.poses.push_back({s, 0.0, 0.0});
    } else {
      const double a = s / radius;
      t.poses.push_back({radius * std::sin(a), radius * (1.0 - std::cos(a)), WrapAngle(a)});
    }
  }
  return t;
}

TEST(LqrTrackerTest, ConstantSpeedLineFitsExactly) {
  LqrTracker tracker;
  const Trajectory ref = Reference(8.0, 0.0, 8.0);
  const TrackerCommand c = tracker.Track(0.0, testing::Ego(0, 0, 0, 0, 8.0), ref);
  ASSERT_EQ(tracker.velocity_profile().size(), 80u);
  for (double v : tracker.velocity_profile()) EXPECT_NEAR(v, 8.0, 1e-9);
  for (double k : tracker.curvature_profile()) EXPECT_NEAR(k, 0.0, 1e-12);
  EXPECT_NEAR(c.acceleration, 0.0, 1e-9);
  EXPECT_NEAR(c.steering_rate, 0.0, 1e-9);
}

TEST(LqrTrackerTest, CircleCurvatureFit) {
  LqrTracker tracker;
  tracker.Track(0.0, testing::Ego(0, 0, 0, 0, 8.0), Reference(8.0, 40.0, 8.0));
  // Heading steps a = v dt / R; the chord projected on the pose heading is R sin(a), so the fitted
  // speed is R sin(a) / dt and kappa = a / (v dt) = a / (R sin a).
  const double a = 8.0 * 0.1 / 40.0;
  const double kappa = a / (40.0 * std::sin(a));
  EXPECT_NEAR(tracker.curvature_profile()[20], kappa, 1e-6);
}

TEST(LqrTrackerTest, LongitudinalGainIsTenElevenths) {
  LqrTracker tracker;
  const TrackerCommand c =
      tracker.Track(0.0, testing::Ego(0, 0, 0, 0, 6.0), Reference(8.0, 0.0, 8.0));
  EXPECT_NEAR(c.acceleration, 10.0 / 11.0 * (8.0 - 6.0), 1e-6);
}

TEST(LqrTrackerTest, StoppingBranch) {
  LqrTracker tracker;
  Trajectory still;
  still.poses.assign(20, Pose2{0, 0, 0});
  const TrackerCommand c = tracker.Track(0.0, testing::Ego(0, 0, 0, 0, 0.15), still);
  EXPECT_NEAR(c.acceleration, -0.5 * 0.15, 1e-9);
  EXPECT_EQ(c.steering_rate, 0.0);
}

TEST(LqrTrackerTest, SteersTowardsTheReference) {
  LqrTracker tracker;
  // Ego 1 m right of a straight reference steers left (positive rate).
  const TrackerCommand c = tracker.Track(0.0, testing::Ego(0, 0, -1.0, 0, 8.0), Reference(8, 0, 8));
  EXPECT_GT(c.steering_rate, 0.0);
}

TEST(KinematicBicycleTest, LagsAndIntegration) {
  const VehicleParameters v;
  EgoState s = testing::Ego(0, 0, 0, 0, 10.0);
  const EgoState n = PropagateBicycle(s, {3.0, 0.5}, 0.1, v);
  EXPECT_NEAR(n.ax, 0.1 / 0.3 * 3.0, 1e-12);
  EXPECT_NEAR(n.pose.x, 1.0, 1e-12);  // old speed
  EXPECT_NEAR(n.vx, 10.0 + 0.1, 1e-12);
  EXPECT_NEAR(n.steering_rate, 0.1 / 0.15 * 0.5, 1e-12);
  EXPECT_NEAR(n.steering_angle, 0.1 * 0.1 / 0.15 * 0.5, 1e-12);
  EXPECT_NEAR(n.yaw_rate, n.vx * std::tan(n.steering_angle) / v.wheel_base, 1e-12);
  EXPECT_NEAR(n.yaw_acceleration, n.yaw_rate / 0.1, 1e-12);
  EXPECT_EQ(n.pose.heading, 0.0);  // old steering angle 0
  s.steering_angle = 1.04;
  EXPECT_NEAR(PropagateBicycle(s, {0.0, 5.0}, 0.1, v).steering_angle, kPi / 3.0, 1e-12);
}

// Closed loop: 10 s tracking, re-planning = the same global reference every step.
// The tracker has no along-track position feedback (only speed), so the lateral (cross-track)
// error is the tracking figure; the position error also holds the along-track lag.
struct TrackingErrors {
  double max_position = 0.0, max_lateral = 0.0, final_speed = 0.0;
};
TrackingErrors TrackFor(const Trajectory& ref, EgoState ego, double seconds, double settle) {
  const VehicleParameters v;
  TwoStageController controller(v);
  TrackingErrors e;
  const int steps = static_cast<int>(std::round(seconds / 0.1));
  for (int k = 0; k < steps; ++k) {
    ego = controller.Step(ego, ref, 0.1 * (k + 1));
    const Pose2 r = ref.PoseAtTime(ego.time);
    const double d = std::hypot(ego.pose.x - r.x, ego.pose.y - r.y);
    const double lateral =
        -(ego.pose.x - r.x) * std::sin(r.heading) + (ego.pose.y - r.y) * std::cos(r.heading);
    if (ego.time >= settle) {
      e.max_position = std::max(e.max_position, d);
      e.max_lateral = std::max(e.max_lateral, std::abs(lateral));
    }
  }
  e.final_speed = ego.vx;
  return e;
}

TEST(TwoStageControllerTest, TracksStraightLine) {
  const TrackingErrors e =
      TrackFor(Reference(10.0, 0.0, 20.0), testing::Ego(0, 0, 0, 0, 10), 10, 0);
  EXPECT_LT(e.max_position, 0.01);
  EXPECT_NEAR(e.final_speed, 10.0, 0.01);
}

TEST(TwoStageControllerTest, RecoversFromLateralOffset) {
  const TrackingErrors e =
      TrackFor(Reference(10.0, 0.0, 20.0), testing::Ego(0, 0, 1.0, 0, 10), 10, 6.0);
  EXPECT_LT(e.max_lateral, 0.1);
}

TEST(TwoStageControllerTest, TracksCircle) {
  // Radius 30 m at 8 m/s, starting on the circle with zero steering: the cross-track error
  // settles below 0.15 m after 6 s; the along-track lag from the start stays below 0.6 m.
  const TrackingErrors e =
      TrackFor(Reference(8.0, 30.0, 20.0), testing::Ego(0, 0, 0, 0, 8), 10, 6.0);
  EXPECT_LT(e.max_lateral, 0.15);
  EXPECT_LT(e.max_position, 0.6);
  EXPECT_NEAR(e.final_speed, 8.0, 0.05);
}

TEST(TwoStageControllerTest, RolloutMatchesSteps) {
  const VehicleParameters v;
  TwoStageController a(v), b(v);
  const Trajectory ref = Reference(8.0, 30.0, 8.0);
  std::vector<EgoState> out;
  a.Rollout(testing::Ego(0, 0, 0, 0, 7), ref, 20, 0.1, &out);
  ASSERT_EQ(out.size(), 21u);
  // The rollout fits the reference once; stepping refits it every step: bit-identical states.
  EgoState s = testing::Ego(0, 0, 0, 0, 7);
  for (int k = 0; k < 20; ++k) {
    s = b.Step(s, ref, 0.1 * (k + 1));
    EXPECT_EQ(out[k + 1].pose.x, s.pose.x) << k;
    EXPECT_EQ(out[k + 1].pose.y, s.pose.y) << k;
    EXPECT_EQ(out[k + 1].pose.heading, s.pose.heading) << k;
    EXPECT_EQ(out[k + 1].vx, s.vx) << k;
    EXPECT_EQ(out[k + 1].steering_angle, s.steering_angle) << k;
  }
}

TEST(LqrTrackerTest, TrackFittedNeedsAFit) {
  LqrTracker tracker;
  EXPECT_THROW(tracker.TrackFitted(0.0, testing::Ego(0, 0, 0, 0, 7)), std::logic_error);
}

TEST(BandedSolverTest, MatchesDenseSolution) {
  // H = tridiag(-1, 4, -1) (n = 5), rhs = H * [1..5].
  std::vector<double> band = {4, -1, 4, -1, 4, -1, 4, -1, 4, 0};
  std::vector<double> rhs = {4 - 2, -1 + 8 - 3, -2 + 12 - 4, -3 + 16 - 5, -4 + 20};
  ASSERT_TRUE(SolveBandedSpd(5, 1, &band, &rhs));
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(rhs[i], i + 1.0, 1e-12);
  std::vector<double> bad = {-1, 0};
  std::vector<double> r = {1};
  EXPECT_FALSE(SolveBandedSpd(1, 1, &bad, &r));
}

}  // namespace
}  // namespace g2dp
