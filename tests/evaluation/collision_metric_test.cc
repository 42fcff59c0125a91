// no_ego_at_fault_collisions and time_to_collision_within_bound on hand-built contacts.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/evaluation/test_scenes.h"

namespace g2dp {
namespace {

using testing::Ego;
using testing::Object;

class CollisionTest : public ::testing::Test {
 protected:
  CollisionTest() : map_(testing::StraightRoad(2)), index_(map_) {}

  // Three identical samples of `ego` with `objects`.
  MetricInput Input(const EgoState& ego, const std::vector<TrackedObject>& objects) {
    return testing::StillSamples(&index_, ego, objects);
  }
  CollisionResult Run(const MetricInput& in) {
    return NoAtFaultCollisions(in, ComputeEgoGeometry(index_, in.vehicle, in.ego));
  }

  Map map_;
  MapIndex index_;
  const VehicleParameters v_;
};

TEST_F(CollisionTest, NoContactScoresOne) {
  const CollisionResult r =
      Run(Input(Ego(0, 0, 0, 0, 5), {Object(1, AgentType::kVehicle, 20, 0, 0, 5)}));
  EXPECT_EQ(r.score, 1.0);
  EXPECT_TRUE(r.collisions.empty());
}

TEST_F(CollisionTest, RearEndIsNotAtFault) {
  const double rear = -v_.rear_length;  // rear bumper x for rear axle at 0
  const CollisionResult r =
      Run(Input(Ego(0, 0, 0, 0, 5), {Object(1, AgentType::kVehicle, rear - 2.25 + 0.3, 0, 0, 8)}));
  ASSERT_EQ(r.collisions.size(), 1u);  // one track collides once
  EXPECT_EQ(r.collisions[0].type, CollisionType::kActiveRear);
  EXPECT_FALSE(r.collisions[0].at_fault);
  EXPECT_EQ(r.score, 1.0);
  EXPECT_NEAR(r.collisions[0].energy, 0.5 * 3.0, 1e-12);
}

TEST_F(CollisionTest, FrontIntoSlowerVehicleIsAtFault) {
  const CollisionResult r = Run(Input(
      Ego(0, 0, 0, 0, 5), {Object(1, AgentType::kVehicle, v_.front_length + 2.25 - 0.3, 0, 0, 2)}));
  ASSERT_EQ(r.collisions.size(), 1u);
  EXPECT_EQ(r.collisions[0].type, CollisionType::kActiveFront);
  EXPECT_TRUE(r.collisions[0].at_fault);
  EXPECT_EQ(r.score, 0.0);
}

TEST_F(CollisionTest, LateralWhileChangingLanesIsAtFault) {
  // Rear axle on the lane boundary, heading 0.1 rad: left corners in lane 2, right in lane 1.
  const EgoState ego = Ego(0, 0, 1.75, 0.1, 5);
  const Vec2 c = v_.BoxAt(ego.pose).center;
  const MetricInput in = Input(ego, {Object(1, AgentType::kVehicle, c.x() - 0.5, 3.9, 0, 5)});
  const EgoGeometry geo = ComputeEgoGeometry(index_, in.vehicle, in.ego);
  EXPECT_FALSE(geo.in_common_lane[0]);
  const CollisionResult r = NoAtFaultCollisions(in, geo);
  ASSERT_EQ(r.collisions.size(), 1u);
  EXPECT_EQ(r.collisions[0].type, CollisionType::kActiveLateral);
  EXPECT_TRUE(r.collisions[0].at_fault);
  EXPECT_EQ(r.score, 0.0);
}

TEST_F(CollisionTest, LateralInOwnLaneIsNotAtFault) {
  const EgoState ego = Ego(0, 0, 0, 0, 5);
  const Vec2 c = v_.BoxAt(ego.pose).center;
  const MetricInput in = Input(ego, {Object(1, AgentType::kVehicle, c.x() - 0.5, 2.1, 0, 5)});
  const EgoGeometry geo = ComputeEgoGeometry(index_, in.vehicle, in.ego);
  EXPECT_TRUE(geo.in_common_lane[0]);
  const CollisionResult r = NoAtFaultCollisions(in, geo);
  ASSERT_EQ(r.collisions.size(), 1u);
  EXPECT_EQ(r.collisions[0].type, CollisionType::kActiveLateral);
  EXPECT_FALSE(r.collisions[0].at_fault);
  EXPECT_EQ(r.score, 1.0);
}

TEST_F(CollisionTest, StoppedEgoIsNotAtFault) {
  const CollisionResult r = Run(Input(
      Ego(0, 0, 0, 0, 0.05), {Object(1, AgentType::kVehicle, v_.front_length + 2.0, 0, kPi, 3)}));
  ASSERT_EQ(r.collisions.size(), 1u);
  EXPECT_EQ(r.collisions[0].type, CollisionType::kStoppedEgo);
  EXPECT_EQ(r.score, 1.0);
}

TEST_F(CollisionTest, ObjectGroupAllowsOneCollisionAtHalf) {
  const double x = v_.front_length + 0.2;
  const TrackedObject cone = Object(1, AgentType::kStaticObject, x, 0.5, 0, 0, 0.5, 0.5);
  const TrackedObject cone2 = Object(2, AgentType::kStaticObject, x, -0.5, 0, 0, 0.5, 0.5);
  const CollisionResult one = Run(Input(Ego(0, 0, 0, 0, 5), {cone}));
  ASSERT_EQ(one.collisions.size(), 1u);
  EXPECT_EQ(one.collisions[0].type, CollisionType::kStoppedTrack);
  EXPECT_EQ(one.score, 0.5);
  EXPECT_EQ(Run(Input(Ego(0, 0, 0, 0, 5), {cone, cone2})).score, 0.0);
}

TEST_F(CollisionTest, StoppedVehicleAndPedestrianGiveZero) {
  const double x = v_.front_length + 2.0;
  EXPECT_EQ(Run(Input(Ego(0, 0, 0, 0, 5), {Object(1, AgentType::kVehicle, x, 0, 0, 0.05)})).score,
            0.0);
  const CollisionResult ped = Run(
      Input(Ego(0, 0, 0, 0, 5),
            {Object(1, AgentType::kPedestrian, v_.front_length + 0.2, 0, kPi / 2, 1.0, 0.5, 0.5)}));
  EXPECT_EQ(ped.at_fault_vru, 1);
  EXPECT_EQ(ped.score, 0.0);
}

// TTC: ego at 10 m/s, a static object ahead whose rear is `gap` m from the front bumper.
TtcResult TtcForGap(const MapIndex& index, double gap) {
  const VehicleParameters v;
  MetricInput in;
  in.map = &index;
  in.ego = {Ego(0, 0, 0, 0, 10)};
  in.objects = {{Object(1, AgentType::kStaticObject, v.front_length + gap + 0.5, 0, 0, 0, 1, 1)}};
  const EgoGeometry geo = ComputeEgoGeometry(index, in.vehicle, in.ego);
  return TimeToCollisionWithinBound(in, geo, NoAtFaultCollisions(in, geo));
}

TEST_F(CollisionTest, TtcOfPointNineFailsAndOneSecondPasses) {
  const TtcResult fail = TtcForGap(index_, 8.95);
  EXPECT_NEAR(fail.min_ttc, 0.9, 1e-9);
  EXPECT_EQ(fail.score, 0.0);
  const TtcResult pass = TtcForGap(index_, 9.95);
  EXPECT_NEAR(pass.min_ttc, 1.0, 1e-9);
  EXPECT_EQ(pass.score, 1.0);
  // Beyond 2.9 s of projection: never.
  EXPECT_TRUE(std::isinf(TtcForGap(index_, 29.5).min_ttc));
  EXPECT_NEAR(TtcForGap(index_, 28.5).min_ttc, 2.9, 1e-9);
}

TEST_F(CollisionTest, TtcIgnoresTracksBehindInLaneAndStoppedEgo) {
  MetricInput in = Input(Ego(0, 0, 0, 0, 10), {Object(1, AgentType::kVehicle, -9.0, 0, 0, 20)});
  EgoGeometry geo = ComputeEgoGeometry(index_, in.vehicle, in.ego);
  EXPECT_EQ(TimeToCollisionWithinBound(in, geo, NoAtFaultCollisions(in, geo)).score, 1.0);
  in = Input(Ego(0, 0, 0, 0, 0.004), {Object(1, AgentType::kVehicle, 9.0, 0, kPi, 10)});
  geo = ComputeEgoGeometry(index_, in.vehicle, in.ego);
  EXPECT_EQ(TimeToCollisionWithinBound(in, geo, NoAtFaultCollisions(in, geo)).score, 1.0);
}

TEST_F(CollisionTest, AtFaultCollisionZeroesTtc) {
  const MetricInput in = Input(
      Ego(0, 0, 0, 0, 5), {Object(1, AgentType::kVehicle, v_.front_length + 2.25 - 0.3, 0, 0, 2)});
  const EgoGeometry geo = ComputeEgoGeometry(index_, in.vehicle, in.ego);
  const TtcResult ttc = TimeToCollisionWithinBound(in, geo, NoAtFaultCollisions(in, geo));
  EXPECT_EQ(ttc.ttc[0], 0.0);
  EXPECT_TRUE(std::isinf(ttc.ttc[1]));  // the collided track is excluded afterwards
  EXPECT_EQ(ttc.score, 0.0);
}

}  // namespace
}  // namespace g2dp
