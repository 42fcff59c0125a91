// ego_is_comfortable: each of the six series just inside and just outside its bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "tests/evaluation/test_scenes.h"

namespace g2dp {
namespace {

// n samples at 0.1 s along +x; `fill` sets the fields of sample i at time t.
std::vector<EgoState> Series(int n, const std::function<void(double, EgoState*)>& fill) {
  std::vector<EgoState> ego;
  for (int i = 0; i < n; ++i) {
    EgoState e = testing::Ego(0.1 * i, i * 1.0, 0.0, 0.0, 10.0);
    fill(0.1 * i, &e);
    ego.push_back(e);
  }
  return ego;
}

double MaxAbs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

const VehicleParameters kVehicle;

TEST(ComfortTest, StraightCruiseIsComfortable) {
  const ComfortResult r = EgoIsComfortable(Series(40, [](double, EgoState*) {}), kVehicle);
  EXPECT_EQ(r.score, 1.0);
  EXPECT_EQ(r.first_violation, "");
}

TEST(ComfortTest, LongitudinalAccelerationBounds) {
  auto run = [](double a) {
    return EgoIsComfortable(Series(30, [a](double, EgoState* e) { e->ax = a; }), kVehicle);
  };
  EXPECT_EQ(run(2.39).score, 1.0);
  EXPECT_EQ(run(2.41).first_violation, "lon_acceleration");
  EXPECT_EQ(run(-4.04).score, 1.0);
  EXPECT_EQ(run(-4.06).first_violation, "lon_acceleration");
  // Exactly on the bound is outside (strict inequality).
  EXPECT_EQ(run(2.40).score, 0.0);
}

TEST(ComfortTest, CentreShiftAddsYawTerms) {
  // a_center.x = ax + d omega^2 + d alpha (nuPlan's shift as coded), d = 1.461.
  const std::vector<EgoState> ego = Series(30, [](double, EgoState* e) {
    e->ax = 1.0;
    e->yaw_rate = 0.5;
    e->yaw_acceleration = 0.2;
  });
  const EgoComfortSeries s = ComputeComfortSeries(ego, kVehicle);
  EXPECT_NEAR(s.lon_acceleration[10], 1.0 + 1.461 * 0.25 + 1.461 * 0.2, 1e-8);
}

TEST(ComfortTest, LateralAccelerationBounds) {
  auto run = [](double a) {
    return EgoIsComfortable(Series(30, [a](double, EgoState* e) { e->ay = a; }), kVehicle);
  };
  EXPECT_EQ(run(4.88).score, 1.0);
  EXPECT_EQ(run(-4.88).score, 1.0);
  EXPECT_EQ(run(4.90).first_violation, "lat_acceleration");
  EXPECT_EQ(run(-4.90).first_violation, "lat_acceleration");
}

TEST(ComfortTest, LongitudinalJerkBounds) {
  // ax = b (t - 0.7) over 13 samples: the jerk series scales with b, so b is set so that its
  // largest magnitude is just below / above 4.13 while the acceleration stays inside its bounds.
  auto series = [](double b) {
    return Series(13, [b](double t, EgoState* e) { e->ax = b * (t - 0.7); });
  };
  const double unit = MaxAbs(ComputeComfortSeries(series(1.0), kVehicle).lon_jerk);
  ASSERT_GT(unit, 0.9);
  EXPECT_EQ(EgoIsComfortable(series(4.129 / unit), kVehicle).score, 1.0);
  EXPECT_EQ(EgoIsComfortable(series(4.131 / unit), kVehicle).first_violation, "lon_jerk");
}

TEST(ComfortTest, InteriorJerkOfARampIsItsSlope) {
  // 40 samples of ax = 0.5 t: where the jerk window only sees interior smoothed values, the
  // smoothed ramp is the ramp shifted by half a sample, so the jerk is exactly the slope.
  const EgoComfortSeries s =
      ComputeComfortSeries(Series(40, [](double t, EgoState* e) { e->ax = 0.5 * t; }), kVehicle);
  for (int i = 11; i <= 28; ++i) EXPECT_NEAR(s.lon_jerk[i], 0.5, 1e-7) << i;
}

TEST(ComfortTest, MagnitudeJerkBounds) {
  // The magnitude |a| = b |t - 0.55| from the (unbounded) lateral channel exercises "jerk".
  auto series = [](double b) {
    return Series(12, [b](double t, EgoState* e) { e->ay = b * (t - 0.55); });
  };
  const double unit = MaxAbs(ComputeComfortSeries(series(1.0), kVehicle).jerk);
  ASSERT_GT(unit, 0.5);
  const ComfortResult inside = EgoIsComfortable(series(8.369 / unit), kVehicle);
  EXPECT_EQ(inside.score, 1.0) << inside.first_violation;
  EXPECT_EQ(EgoIsComfortable(series(8.371 / unit), kVehicle).first_violation, "jerk");
}

TEST(ComfortTest, YawRateBounds) {
  auto run = [](double w) {
    return EgoIsComfortable(Series(30, [w](double t, EgoState* e) { e->pose.heading = w * t; }),
                            kVehicle);
  };
  const EgoComfortSeries s = ComputeComfortSeries(
      Series(30, [](double t, EgoState* e) { e->pose.heading = 0.94 * t; }), kVehicle);
  EXPECT_NEAR(s.yaw_rate[0], 0.94, 1e-8);
  EXPECT_NEAR(s.yaw_rate[15], 0.94, 1e-8);
  EXPECT_EQ(run(0.94).score, 1.0);
  EXPECT_EQ(run(0.96).first_violation, "yaw_rate");
  EXPECT_EQ(run(-0.96).first_violation, "yaw_rate");
}

TEST(ComfortTest, YawRateAcrossTheWrapIsUnwrapped) {
  // Heading crosses +pi at 0.5 rad/s: unwrapping keeps the rate at 0.5.
  const ComfortResult r = EgoIsComfortable(
      Series(30, [](double t, EgoState* e) { e->pose.heading = WrapAngle(3.0 + 0.5 * t); }),
      kVehicle);
  EXPECT_EQ(r.score, 1.0);
}

TEST(ComfortTest, YawAccelerationBounds) {
  // heading = alpha t^2 / 2 over 5 samples (yaw rate stays below 0.95); the fields yaw_rate and
  // yaw_acceleration stay 0 so the centre shift does not move the longitudinal series.
  auto run = [](double alpha) {
    return EgoIsComfortable(
        Series(5, [alpha](double t, EgoState* e) { e->pose.heading = 0.5 * alpha * t * t; }),
        kVehicle);
  };
  EXPECT_EQ(run(1.92).score, 1.0);
  EXPECT_EQ(run(1.94).first_violation, "yaw_acceleration");
  EXPECT_EQ(run(-1.94).first_violation, "yaw_acceleration");
}

}  // namespace
}  // namespace g2dp
