// nuPlan's LQR tracker against an independent numpy replica (tests/evaluation/golden/
// make_lqr_golden.py: the fits solved with pinv as nuPlan solves them) on an accelerating
// reference of varying curvature, the ego off it in position, heading, speed and steering. The
// penalties and weights are pinned: another value moves the command past the tolerance.
#include <gtest/gtest.h>

#include "evaluation/lqr_tracker.h"
#include "tests/evaluation/test_scenes.h"

namespace g2dp {
namespace {

const nlohmann::json& Golden() {
  static const nlohmann::json golden = testing::ReadGolden("lqr_golden.json");
  return golden;
}

Trajectory Reference() {
  Trajectory t;
  t.dt = Golden()["dt"];
  for (const nlohmann::json& p : Golden()["poses"]) t.poses.push_back({p[0], p[1], p[2]});
  return t;
}

EgoState EgoOf(const nlohmann::json& c) {
  EgoState e;
  e.time = c["time"];
  e.pose = {c["ego"][0], c["ego"][1], c["ego"][2]};
  e.vx = c["ego"][3];
  e.steering_angle = c["ego"][4];
  return e;
}

TEST(LqrGoldenTest, CommandsAndProfilesMatchTheNumpyReplica) {
  const Trajectory reference = Reference();
  ASSERT_EQ(Golden()["cases"].size(), 3u);
  for (const nlohmann::json& c : Golden()["cases"]) {
    LqrTracker tracker;
    const TrackerCommand cmd = tracker.Track(c["time"], EgoOf(c), reference);
    EXPECT_NEAR(cmd.acceleration, c["acceleration"].get<double>(), 1e-7) << c["time"];
    EXPECT_NEAR(cmd.steering_rate, c["steering_rate"].get<double>(), 1e-7) << c["time"];
    const std::vector<double> v = c["velocity_profile"], k = c["curvature_profile"];
    ASSERT_EQ(tracker.velocity_profile().size(), v.size());
    for (size_t i = 0; i < v.size(); ++i) {
      EXPECT_NEAR(tracker.velocity_profile()[i], v[i], 1e-7) << i;
      EXPECT_NEAR(tracker.curvature_profile()[i], k[i], 1e-8) << i;
    }
  }
}

TEST(LqrGoldenTest, PenaltiesAndWeightsArePinned) {
  const Trajectory reference = Reference();
  const nlohmann::json& c = Golden()["cases"][1];
  const double accel = c["acceleration"], rate = c["steering_rate"];
  auto moved = [&](void (*edit)(LqrTrackerOptions*)) {
    LqrTrackerOptions o;
    edit(&o);
    LqrTracker tracker(o);
    const TrackerCommand cmd = tracker.Track(c["time"], EgoOf(c), reference);
    return std::max(std::abs(cmd.acceleration - accel), std::abs(cmd.steering_rate - rate));
  };
  EXPECT_GT(moved([](LqrTrackerOptions* o) { o->jerk_penalty = 1e-3; }), 1e-5);
  EXPECT_GT(moved([](LqrTrackerOptions* o) { o->curvature_rate_penalty = 1e-1; }), 1e-5);
  EXPECT_GT(moved([](LqrTrackerOptions* o) { o->q_longitudinal = 5.0; }), 1e-5);
  EXPECT_GT(moved([](LqrTrackerOptions* o) { o->q_heading_error = 5.0; }), 1e-5);
  EXPECT_GT(moved([](LqrTrackerOptions* o) { o->q_lateral_error = 2.0; }), 1e-5);
  EXPECT_GT(moved([](LqrTrackerOptions* o) { o->tracking_horizon = 9; }), 1e-5);
}

}  // namespace
}  // namespace g2dp
