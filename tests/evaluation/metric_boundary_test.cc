// Each threshold at, just below and just above its value (nuPlan's: collision stopped speed
// 0.05 m/s, TTC stopped speed 0.005 m/s, making-progress ratio 0.2, "behind" at 150 degrees),
// the collision classes and groups, and the edge cases of progress along the expert route.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/evaluation/test_scenes.h"

namespace g2dp {
namespace {

using testing::Ego;
using testing::Object;

class MetricBoundaryTest : public ::testing::Test {
 protected:
  MetricBoundaryTest() : map_(testing::StraightRoad(2)), index_(map_) {}

  // Three identical samples of `ego` with `objects`.
  MetricInput Input(const EgoState& ego, const std::vector<TrackedObject>& objects) const {
    return testing::StillSamples(&index_, ego, objects);
  }
  CollisionResult Collide(const EgoState& ego, const std::vector<TrackedObject>& objects) const {
    const MetricInput in = Input(ego, objects);
    return NoAtFaultCollisions(in, ComputeEgoGeometry(index_, in.vehicle, in.ego));
  }
  // The class of the single collision of ego (rear axle at the origin) at `ego_speed` with a
  // vehicle overlapping its front bumper by 0.3 m at `track_speed`.
  CollisionType FrontContact(double ego_speed, double track_speed) const {
    const CollisionResult r =
        Collide(Ego(0, 0, 0, 0, ego_speed),
                {Object(1, AgentType::kVehicle, v_.front_length + 2.25 - 0.3, 0, 0, track_speed)});
    EXPECT_EQ(r.collisions.size(), 1u);
    return r.collisions.empty() ? CollisionType::kActiveLateral : r.collisions[0].type;
  }
  TtcResult Ttc(const MetricInput& in) const {
    const EgoGeometry geo = ComputeEgoGeometry(index_, in.vehicle, in.ego);
    return TimeToCollisionWithinBound(in, geo, NoAtFaultCollisions(in, geo));
  }

  Map map_;
  MapIndex index_;
  const VehicleParameters v_;
};

TEST_F(MetricBoundaryTest, StoppedEgoAtMostFiveCentimetresPerSecond) {
  EXPECT_EQ(FrontContact(0.05, 2.0), CollisionType::kStoppedEgo);     // at
  EXPECT_EQ(FrontContact(0.0499, 2.0), CollisionType::kStoppedEgo);   // below
  EXPECT_EQ(FrontContact(0.0501, 2.0), CollisionType::kActiveFront);  // above
}

TEST_F(MetricBoundaryTest, StoppedTrackAtMostFiveCentimetresPerSecond) {
  EXPECT_EQ(FrontContact(5.0, 0.05), CollisionType::kStoppedTrack);
  EXPECT_EQ(FrontContact(5.0, 0.0499), CollisionType::kStoppedTrack);
  EXPECT_EQ(FrontContact(5.0, 0.0501), CollisionType::kActiveFront);
}

TEST_F(MetricBoundaryTest, TtcSkippedAtMostHalfACentimetrePerSecond) {
  // An oncoming vehicle 5 m ahead of the bumper at 10 m/s: projected contact at 0.5 s.
  auto ttc = [&](double ego_speed) {
    return Ttc(Input(Ego(0, 0, 0, 0, ego_speed),
                     {Object(1, AgentType::kVehicle, v_.front_length + 5.0 + 2.25, 0, kPi, 10.0)}));
  };
  EXPECT_EQ(ttc(0.005).score, 1.0);  // at: skipped
  EXPECT_TRUE(std::isinf(ttc(0.005).min_ttc));
  EXPECT_EQ(ttc(0.0049).score, 1.0);  // below
  const TtcResult above = ttc(0.0051);
  EXPECT_EQ(above.score, 0.0);
  EXPECT_NEAR(above.min_ttc, 0.5, 0.11);  // the 5 m gap closes at 10 m/s
}

// The track's centre 3 m from the rear axle at `degrees` from the ego heading overlaps the ego's
// left rear.
TEST_F(MetricBoundaryTest, BehindMeansMoreThanOneHundredFiftyDegrees) {
  auto contact = [&](double degrees) {
    const double a = degrees * kPi / 180.0;
    const CollisionResult r =
        Collide(Ego(0, 0, 0, 0, 5.0),
                {Object(1, AgentType::kVehicle, 3 * std::cos(a), 3 * std::sin(a), 0, 3.0)});
    EXPECT_EQ(r.collisions.size(), 1u) << degrees;
    return r.collisions.empty() ? CollisionType::kStoppedEgo : r.collisions[0].type;
  };
  EXPECT_EQ(contact(150.01), CollisionType::kActiveRear);
  EXPECT_EQ(contact(149.99), CollisionType::kActiveLateral);  // in its lane: not at fault
  EXPECT_EQ(contact(170.0), CollisionType::kActiveRear);
}

TEST_F(MetricBoundaryTest, StoppedEgoHittingAStaticObjectIsNotAtFault) {
  const CollisionResult r =
      Collide(Ego(0, 0, 0, 0, 0.0),
              {Object(1, AgentType::kStaticObject, v_.front_length + 0.2, 0, 0, 0, 0.5, 0.5)});
  ASSERT_EQ(r.collisions.size(), 1u);
  EXPECT_EQ(r.collisions[0].type, CollisionType::kStoppedEgo);
  EXPECT_FALSE(r.collisions[0].at_fault);
  EXPECT_EQ(r.at_fault_object, 0);
  EXPECT_EQ(r.score, 1.0);
}

TEST_F(MetricBoundaryTest, BicycleCountsAsVulnerableRoadUser) {
  const CollisionResult r =
      Collide(Ego(0, 0, 0, 0, 5.0),
              {Object(1, AgentType::kBicycle, v_.front_length + 0.2, 0, kPi / 2, 2.0, 1.8, 0.6)});
  ASSERT_EQ(r.collisions.size(), 1u);
  EXPECT_TRUE(r.collisions[0].at_fault);
  EXPECT_EQ(r.at_fault_vru, 1);
  EXPECT_EQ(r.at_fault_vehicle, 0);
  EXPECT_EQ(r.score, 0.0);
}

TEST_F(MetricBoundaryTest, MixedGroupsMultiply) {
  const double x = v_.front_length + 0.2;
  const TrackedObject cone = Object(1, AgentType::kStaticObject, x, 0.6, 0, 0, 0.5, 0.5);
  const TrackedObject pedestrian = Object(2, AgentType::kPedestrian, x, -0.6, 0, 1.0, 0.5, 0.5);
  // A cone (0.5) and a rear-ender (not at fault): 0.5.
  const TrackedObject rear = Object(3, AgentType::kVehicle, -v_.rear_length - 2.25 + 0.3, 0, 0, 8);
  const CollisionResult half = Collide(Ego(0, 0, 0, 0, 5.0), {cone, rear});
  EXPECT_EQ(half.collisions.size(), 2u);
  EXPECT_EQ(half.at_fault_object, 1);
  EXPECT_EQ(half.score, 0.5);
  // A cone and a pedestrian: (1 - 1/2) * (1 - 1/1) = 0.
  const CollisionResult zero = Collide(Ego(0, 0, 0, 0, 5.0), {cone, pedestrian});
  EXPECT_EQ(zero.at_fault_object, 1);
  EXPECT_EQ(zero.at_fault_vru, 1);
  EXPECT_EQ(zero.score, 0.0);
}

// Progress along an expert route of `expert_progress` m (set directly) for an ego that stands
// at x = 20 (G = 0): ratio = max(G, 2) / max(E, 2) = 2 / E.
ProgressResult StandingAgainst(const MapIndex& index, double expert_progress) {
  std::vector<Vec2> expert;
  for (int i = 0; i <= 10; ++i) expert.emplace_back(10.0 + i, 0.0);
  ExpertRoute route = BuildExpertRoute(index, expert);
  route.expert_progress = expert_progress;
  const MetricInput in = testing::StraightDrive(&index, 20, testing::RearAxleForCenter(20.0), 0, 0);
  return ProgressAlongExpertRoute(index, ComputeEgoGeometry(index, in.vehicle, in.ego), route);
}

TEST_F(MetricBoundaryTest, MakingProgressFromARatioOfPointTwo) {
  const ProgressResult at = StandingAgainst(index_, 10.0);
  EXPECT_EQ(at.ratio, 0.2);  // 2 / 10, the double nearest 0.2
  EXPECT_EQ(at.making_progress, 1.0);
  EXPECT_EQ(StandingAgainst(index_, 9.99).making_progress, 1.0);   // ratio 0.2002
  EXPECT_EQ(StandingAgainst(index_, 10.01).making_progress, 0.0);  // ratio 0.1998
}

// Ego driving backwards `distance` m along lane 1 against a 50 m expert route.
ProgressResult Backwards(const MapIndex& index, double distance) {
  std::vector<Vec2> expert;
  for (int i = 0; i <= 50; ++i) expert.emplace_back(10.0 + i, 0.0);
  const ExpertRoute route = BuildExpertRoute(index, expert);
  MetricInput in;
  for (int i = 0; i <= 10; ++i) {
    in.ego.push_back(Ego(0.1 * i, testing::RearAxleForCenter(30.0 - distance * i / 10.0), 0, 0, 0));
  }
  return ProgressAlongExpertRoute(index, ComputeEgoGeometry(index, in.vehicle, in.ego), route);
}

TEST_F(MetricBoundaryTest, BehindByMoreThanTwoMetresScoresZero) {
  EXPECT_NEAR(Backwards(index_, 2.5).ego_progress, -2.5, 1e-9);
  EXPECT_EQ(Backwards(index_, 2.5).ratio, 0.0);
  EXPECT_EQ(Backwards(index_, 2.5).making_progress, 0.0);
  EXPECT_NEAR(Backwards(index_, 1.5).ratio, 2.0 / 50.0, 1e-9);  // floored at 2 m
}

TEST_F(MetricBoundaryTest, EmptyExpertRouteScoresOne) {
  const MetricInput in = testing::StraightDrive(&index_, 10, 0.0, 0.0, 5.0);
  const ProgressResult r =
      ProgressAlongExpertRoute(index_, ComputeEgoGeometry(index_, in.vehicle, in.ego), {});
  EXPECT_EQ(r.ratio, 1.0);
  EXPECT_EQ(r.making_progress, 1.0);
  // An expert off every lane has an empty route too.
  EXPECT_TRUE(BuildExpertRoute(index_, {{0, 50}, {1, 50}}).roadblocks.empty());
}

TEST_F(MetricBoundaryTest, SkippedRoadblockCountsItsLength) {
  // Lanes 1 [0, 100], 2 [100, 110], 3 [110, 200] in three roadblocks; the ego jumps from x = 95
  // (lane 1) to x = 115 (lane 3): 5 + 5 + the skipped 10 m = 20 m.
  Map map;
  map.lanes.push_back(testing::StraightLane(1, 0.0, 100.0, 0.0, 10, 15.0));
  map.lanes.push_back(testing::StraightLane(2, 100.0, 110.0, 0.0, 11, 15.0));
  map.lanes.push_back(testing::StraightLane(3, 110.0, 200.0, 0.0, 12, 15.0));
  map.lanes[0].successors = {2};
  map.lanes[1].successors = {3};
  map.BuildIndex();
  const MapIndex index(map);
  std::vector<Vec2> expert;
  for (int i = 0; i <= 50; ++i) expert.emplace_back(80.0 + i, 0.0);
  const ExpertRoute route = BuildExpertRoute(index, expert);
  ASSERT_EQ(route.roadblocks.size(), 3u);
  const std::vector<double> p =
      ProgressAlongRoadblocks(index, route.roadblocks, {{95, 0}, {115, 0}});
  EXPECT_NEAR(p[1], 20.0, 1e-9);
  // Off every roadblock with nothing after it: progress 0.
  EXPECT_EQ(ProgressAlongRoadblocks(index, route.roadblocks, {{95, 0}, {95, 30}})[1], 0.0);
}

}  // namespace
}  // namespace g2dp
