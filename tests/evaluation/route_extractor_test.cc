// nuPlan's route extraction (get_route, remove_extra_lane_connectors, get_route_simplified,
// extract_corners_route, get_connecting_route_object) on a fork through an intersection, and the
// metrics that read it there: TTC's lateral candidates and the connector speed-limit rule.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/evaluation/test_scenes.h"

namespace g2dp {
namespace {

using testing::Ego;
using testing::Object;
using Ids = std::vector<int>;

class RouteExtractorTest : public ::testing::Test {
 protected:
  RouteExtractorTest() : map_(testing::ForkIntersection()), index_(map_) {}

  // Lane indices of lane ids (the route functions speak indices).
  Ids Idx(const Ids& lane_ids) const {
    Ids out;
    for (int id : lane_ids) out.push_back(index_.IndexOf(id));
    return out;
  }
  RouteObjects Route(const std::vector<Ids>& entries) const {
    RouteObjects route;
    for (const Ids& e : entries) route.push_back(Idx(e));
    return route;
  }

  Map map_;
  MapIndex index_;
  const VehicleParameters v_;
};

// Points of the fork: (3, 0.5) lies in both connectors, (8, -0.5) and (19.5, -1) in 11 only
// ((19.5, -1) is 6.4 m from connector 12), (15, 6) in 12 only.
const Vec2 kBoth(3.0, 0.5);
const Vec2 kOnly11Near12(8.0, -0.5);
const Vec2 kOnly11Far(19.5, -1.0);
const Vec2 kOnly12(15.0, 6.0);

TEST_F(RouteExtractorTest, FixturePointsLieWhereTheTestsAssume) {
  std::vector<int> at;
  index_.RouteObjectsAt(kBoth, &at);
  EXPECT_EQ(at.size(), 2u);
  index_.RouteObjectsAt(kOnly11Near12, &at);
  EXPECT_EQ(at, Idx({11}));
  EXPECT_LT(index_.DistanceToLane(index_.IndexOf(12), kOnly11Near12), 5.0);
  index_.RouteObjectsAt(kOnly11Far, &at);
  EXPECT_EQ(at, Idx({11}));
  EXPECT_GT(index_.DistanceToLane(index_.IndexOf(12), kOnly11Far), 5.0);
  index_.RouteObjectsAt(kOnly12, &at);
  EXPECT_EQ(at, Idx({12}));
}

TEST_F(RouteExtractorTest, DriveThroughTheForkEndsInOneConnector) {
  std::vector<Vec2> points;
  for (double x = -10.5; x <= 30.0; x += 1.0) points.emplace_back(x, 0.3);
  const RouteObjects route = ExtractCenterRoute(index_, points);
  ASSERT_EQ(route.size(), points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const double x = points[i].x();
    const Ids expected = x <= 0.0 ? Idx({1}) : x < 20.0 ? Idx({11}) : Idx({2});
    EXPECT_EQ(route[i], expected) << "x = " << x;
  }
  const RouteRoadblocks blocks = BuildRouteRoadblocks(index_, route);
  ASSERT_EQ(blocks.size(), 3u);
  EXPECT_EQ(blocks[0].baseline_lane, index_.IndexOf(1));
  EXPECT_EQ(blocks[1].baseline_lane, index_.IndexOf(11));
  EXPECT_EQ(blocks[2].baseline_lane, index_.IndexOf(2));
}

TEST_F(RouteExtractorTest, AntiFlickerKeepsNearPreviousConnectorAfterMapSearch) {
  // From 12 to a point of 11 that is within 5 m of 12: the map search finds 11, the rule keeps 12.
  const RouteObjects route = ExtractCenterRoute(index_, {{-10, 0}, {-5, 0}, kOnly12, {16.0, 0.0}});
  EXPECT_EQ(route[2], Idx({12}));
  EXPECT_EQ(route[3], Idx({12}));
}

TEST_F(RouteExtractorTest, AntiFlickerWithNothingNearKeepsTheMapSearch) {
  // No previous connector within 5 m: nuPlan keeps the map search's [11], it does not empty it.
  const RouteObjects route = ExtractCenterRoute(index_, {{-10, 0}, {-5, 0}, kOnly12, kOnly11Far});
  EXPECT_EQ(route[3], Idx({11}));
}

TEST_F(RouteExtractorTest, AntiFlickerOnlyFromTheThirdPoint) {
  // The same jump at index 1: no rule, the map search's [11] stands.
  const RouteObjects route = ExtractCenterRoute(index_, {kOnly12, {16.0, 0.0}});
  EXPECT_EQ(route[1], Idx({11}));
}

TEST_F(RouteExtractorTest, AntiFlickerKeepsConnectorWhenEmptyInsideIntersection) {
  // (10, 10) is in the intersection but in no connector; 12 passes within 5 m of it.
  const RouteObjects route = ExtractCenterRoute(index_, {{-10, 0}, {-5, 0}, kOnly12, {10, 10}});
  EXPECT_EQ(route[3], Idx({12}));
  // (10, -6) is outside the intersection: the empty map search stands.
  const RouteObjects out = ExtractCenterRoute(index_, {{-10, 0}, {-5, 0}, kOnly12, {10, -6}});
  EXPECT_TRUE(out[3].empty());
}

TEST_F(RouteExtractorTest, AntiFlickerNotAppliedWhenCandidatesSucceed) {
  // [11, 12] then a point of 11 only: the candidates give [11]; the rule (which would restore
  // [11, 12], 12 being within 5 m) does not run. The empty last entry stops the backward pass.
  const RouteObjects route =
      ExtractCenterRoute(index_, {{-10, 0}, {-5, 0}, kBoth, kOnly11Near12, {10, -6}});
  EXPECT_EQ(route[3], Idx({11}));
  EXPECT_TRUE(route[4].empty());
}

TEST_F(RouteExtractorTest, BackwardPassReplacesOnlyStrictlyLongerSupersets) {
  // Equal sets in another order: not replaced (the first object, which the metrics read, stays).
  EXPECT_EQ(RemoveExtraLaneConnectors(index_, Route({{11, 12}, {12, 11}}))[0], Idx({11, 12}));
  EXPECT_EQ(RemoveExtraLaneConnectors(index_, Route({{11, 12}, {12}}))[0], Idx({12}));
}

TEST_F(RouteExtractorTest, BackwardPassEmptiesMultiConnectorEntriesBeforeAnEmptyOne) {
  const RouteObjects route =
      RemoveExtraLaneConnectors(index_, Route({{1}, {11, 12}, {11, 12}, {}}));
  EXPECT_EQ(route[0], Idx({1}));  // single entries stop the cascade
  EXPECT_TRUE(route[1].empty());
  EXPECT_TRUE(route[2].empty());
}

TEST_F(RouteExtractorTest, BackwardPassTrimsToIncomingEdgesOfTheNextLaneOnly) {
  // Next entry a lane: the connectors that are its incoming edges.
  EXPECT_EQ(RemoveExtraLaneConnectors(index_, Route({{11, 12}, {3}}))[0], Idx({12}));
  // Only the next entry's first object counts: 3's incoming edge is 12, 2's is 11.
  EXPECT_EQ(RemoveExtraLaneConnectors(index_, Route({{11, 12}, {3, 2}}))[0], Idx({12}));
  // Next entry a connector: no trimming by incoming edges.
  EXPECT_EQ(RemoveExtraLaneConnectors(index_, Route({{11, 12}, {11, 2}}))[0], Idx({11, 12}));
  // Nothing incoming: the entry stays.
  EXPECT_EQ(RemoveExtraLaneConnectors(index_, Route({{11, 12}, {1}}))[0], Idx({11, 12}));
}

TEST_F(RouteExtractorTest, SimplifiedRouteSkipsRepeatsAndEmptyEntries) {
  const RouteRoadblocks blocks =
      BuildRouteRoadblocks(index_, Route({{}, {1}, {1}, {}, {11, 12}, {12}, {3}}));
  ASSERT_EQ(blocks.size(), 3u);
  EXPECT_EQ(blocks[0].roadblock, index_.lane(index_.IndexOf(1)).roadblock);
  // {12} shares 12 with {11, 12}: dropped, so the connector roadblock is 11's (the first object).
  EXPECT_EQ(blocks[1].baseline_lane, index_.IndexOf(11));
  EXPECT_EQ(blocks[2].baseline_lane, index_.IndexOf(3));
  EXPECT_TRUE(BuildRouteRoadblocks(index_, Route({{}, {}})).empty());
}

TEST_F(RouteExtractorTest, CornerCandidatesSeededAtIndexOne) {
  // Step 0 off the map (no candidates). At step 1 FL's map search [12] seeds the candidates, so RL,
  // which lies in both connectors, gets [12] only; RR's map search [11] joins them before FR.
  const std::array<Vec2, 4> off{Vec2(-50, 50), Vec2(-50, 50), Vec2(-50, 50), Vec2(-50, 50)};
  const auto corners = ExtractCornerRoutes(index_, {off, {kOnly12, kBoth, kOnly11Far, kBoth}});
  EXPECT_EQ(corners[1][0], Idx({12}));
  EXPECT_EQ(corners[1][1], Idx({12}));
  EXPECT_EQ(corners[1][2], Idx({11}));
  EXPECT_EQ(corners[1][3], Idx({12, 11}));  // the candidates' order, not the map search's
  // The same corners at step 2 (after an off-map step 1): no seeding, RL's map search is [11, 12].
  const auto later = ExtractCornerRoutes(index_, {off, off, {kOnly12, kBoth, kOnly11Far, kBoth}});
  EXPECT_EQ(later[2][1].size(), 2u);
}

TEST_F(RouteExtractorTest, ConnectedCornersNeedASharedObject) {
  // FL, RL, RR, FR as lane ids; ids -> indices.
  auto corners = [&](const Ids& fl, const Ids& rl, const Ids& rr, const Ids& fr) {
    return std::array<Ids, 4>{Idx(fl), Idx(rl), Idx(rr), Idx(fr)};
  };
  // All in 11: common.
  EXPECT_TRUE(CornersInCommonOrConnected(index_, corners({11}, {11}, {11}, {11})));
  // Rear in lane 1, front in its successor 11: A = B = {1, 11}.
  EXPECT_TRUE(CornersInCommonOrConnected(index_, corners({11}, {1}, {1}, {11})));
  // Rear connected (RL = 11 is an outgoing edge of RR = 1), A = {1, 12}, B = {11}: both non-empty
  // but A intersect B is empty, so the ego is not in one lane.
  EXPECT_FALSE(CornersInCommonOrConnected(index_, corners({12}, {11}, {1}, {11})));
  // Rear corners not connected (11 and 12 are siblings).
  EXPECT_FALSE(CornersInCommonOrConnected(index_, corners({11}, {11}, {12}, {12})));
  // A corner in no object.
  EXPECT_FALSE(CornersInCommonOrConnected(index_, corners({11}, {11}, {11}, {})));
}

// Ego on connector 11 (all corners in it: "in one lane"), a vehicle 3.4 m to its left driving
// across its path at 5 m/s. `x` moves the scene along the road.
MetricInput CrossingScene(const MapIndex* map, double x) {
  MetricInput in;
  in.map = map;
  for (int i = 0; i < 3; ++i) {
    in.ego.push_back(Ego(0.1 * i, x, 0.0, 0.0, 5.0));
    in.objects.push_back({Object(9, AgentType::kVehicle, x + 1.0, 5.0, -M_PI / 2, 5.0)});
  }
  return in;
}

TEST_F(RouteExtractorTest, TtcTakesLateralTracksInAnIntersection) {
  const MetricInput in = CrossingScene(&index_, 8.0);
  const EgoGeometry geo = ComputeEgoGeometry(index_, in.vehicle, in.ego);
  ASSERT_TRUE(geo.in_common_lane[0]);
  ASSERT_TRUE(index_.InIntersection(in.ego[0].pose.position()));
  const TtcResult r = TimeToCollisionWithinBound(in, geo, NoAtFaultCollisions(in, geo));
  EXPECT_EQ(r.score, 0.0);
  EXPECT_LT(r.min_ttc, 0.95);
}

TEST_F(RouteExtractorTest, TtcIgnoresLateralTracksInOneLaneOutsideIntersections) {
  const MetricInput in = CrossingScene(&index_, 60.0);  // on lane 2
  const EgoGeometry geo = ComputeEgoGeometry(index_, in.vehicle, in.ego);
  ASSERT_TRUE(geo.in_common_lane[0]);
  const TtcResult r = TimeToCollisionWithinBound(in, geo, NoAtFaultCollisions(in, geo));
  EXPECT_EQ(r.score, 1.0);
  EXPECT_TRUE(std::isinf(r.min_ttc));
}

// Three samples at centre x = 1, 2, 3 (y = 0.3, inside both connectors) at `speed`.
SpeedLimitResult SpeedOnForkStart(const MapIndex& index, double speed) {
  const VehicleParameters v;
  std::vector<EgoState> ego;
  for (int i = 0; i < 3; ++i) {
    ego.push_back(Ego(0.1 * i, 1.0 + i - v.rear_axle_to_center(), 0.3, 0.0, speed));
  }
  const EgoGeometry geo = ComputeEgoGeometry(index, v, ego);
  return SpeedLimitCompliance(index, geo, ego);
}

TEST_F(RouteExtractorTest, ConnectorSpeedLimitIsMaxOverEdgesOfAllConnectors) {
  // Connectors 11 and 12 (own limit 5): edges 1 (10), 2 (20), 3 (25) -> limit 25.
  EXPECT_EQ(SpeedOnForkStart(index_, 24.9).score, 1.0);
  const SpeedLimitResult over = SpeedOnForkStart(index_, 26.0);
  EXPECT_LT(over.score, 1.0);
  EXPECT_NEAR(over.max_overspeed, 1.0, 1e-9);
}

TEST_F(RouteExtractorTest, ConnectorSpeedLimitUnknownWhenAnEdgeHasNone) {
  const Map map = testing::ForkIntersection(/*lane3_speed_limit=*/0.0);
  const MapIndex index(map);
  EXPECT_EQ(SpeedOnForkStart(index, 40.0).score, 1.0);
}

}  // namespace
}  // namespace g2dp
