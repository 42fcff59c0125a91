// The pdm refiner on a straight one-lane road: the STR proposal set (sample + 3 sample paths x 5
// speeds + centreline x 5 speeds), a sample through a static obstacle loses to a collision-free
// IDM proposal, a clean sample keeps its score, and an unavoidable collision triggers the brake.
#include "refine/pdm_refiner.h"

#include <gtest/gtest.h>

#include "tests/refine/refine_test_util.h"

namespace g2dp {
namespace {

// One straight lane along +x from (0, 0) to (300, 0), 4 m wide, with its drivable area.
struct RoadScene {
  Map map;
  Route route;
  VehicleParameters vehicle;
  PlannerInput input;
  Trajectory sample;
};

std::unique_ptr<RoadScene> MakeRoad(double speed, double speed_limit) {
  auto scene = std::make_unique<RoadScene>();
  Lane lane;
  lane.id = 1;
  lane.width = 4.0;
  lane.speed_limit = speed_limit;
  lane.roadblock_id = 10;
  std::vector<Vec2> center, left, right;
  for (int i = 0; i <= 30; ++i) {
    center.emplace_back(10.0 * i, 0.0);
    left.emplace_back(10.0 * i, 2.0);
    right.emplace_back(10.0 * i, -2.0);
  }
  lane.centerline = Polyline(center);
  lane.left_boundary = left;
  lane.right_boundary = right;
  scene->map.lanes.push_back(lane);
  scene->map.drivable_area.push_back(scene->map.lanes[0].AsPolygon());
  scene->map.BuildIndex();
  scene->route.lane_ids = {1};
  scene->input.map = &scene->map;
  scene->input.route = &scene->route;
  scene->input.vehicle = &scene->vehicle;
  scene->input.ego.pose = Pose2{20.0, 0.0, 0.0};
  scene->input.ego.vx = speed;
  scene->sample = testing::RolloutSample(scene->input.ego.pose, speed, 0.0, 0.0, 31, 0.1);
  return scene;
}

void AddAgent(RoadScene* scene, double x, double y, double vx, AgentType type) {
  ObservedAgent agent;
  agent.id = static_cast<int>(scene->input.agents.size()) + 1;
  agent.type = type;
  agent.length = 4.5;
  agent.width = 2.0;
  AgentState state;
  state.x = x;
  state.y = y;
  state.heading = vx < 0.0 ? kPi : 0.0;
  state.vx = vx;
  state.valid = true;
  agent.history = {state};
  scene->input.agents.push_back(agent);
}

RefineRequest RequestOf(const RoadScene& scene) {
  RefineRequest request;
  request.sample = &scene.sample;
  request.input = &scene.input;
  return request;
}

TEST(PdmRefinerTest, ProposalSetMatchesStrClosed) {
  auto scene = MakeRoad(8.0, 10.0);
  PdmRefiner refiner(PdmRefinerOptions{});
  const RefineResult result = refiner.Refine(RequestOf(*scene));
  ASSERT_EQ(result.summary.status, RefineStatus::kSuccess) << result.summary.BriefReport();
  EXPECT_EQ(result.summary.num_candidates, 1 + 5 + 15);
  ASSERT_EQ(refiner.last_scores().size(), 21u);
  EXPECT_EQ(refiner.last_scores()[0].name, "sample");
  for (const PdmProposalScore& s : refiner.last_scores()) {
    EXPECT_GE(s.score, 0.0);
    EXPECT_LE(s.score, 1.0 + 1e-12);
  }
  // The clean sample drives in its lane without collisions.
  EXPECT_EQ(refiner.last_scores()[0].multiplier, 1.0);
  EXPECT_GE(result.summary.objective_after, result.summary.objective_before);
  EXPECT_EQ(result.trajectory.size(), 31);
}

TEST(PdmRefinerTest, SampleThroughAnObstacleLosesToACollisionFreeProposal) {
  auto scene = MakeRoad(8.0, 10.0);
  AddAgent(scene.get(), 42.0, 0.0, 0.0, AgentType::kStaticObject);
  PdmRefiner refiner(PdmRefinerOptions{});
  const RefineResult result = refiner.Refine(RequestOf(*scene));
  ASSERT_EQ(result.summary.status, RefineStatus::kSuccess);
  EXPECT_LT(refiner.last_scores()[0].multiplier, 1.0);  // the sample collides
  EXPECT_NE(result.summary.winner_name, "sample");
  EXPECT_FALSE(result.summary.returned_input);
  const OrientedBox obstacle{Vec2(42.0, 0.0), 0.0, 4.5, 2.0};
  for (const Pose2& pose : result.trajectory.poses) {
    EXPECT_GT(SignedDistance(scene->vehicle.BoxAt(pose), obstacle), 0.0);
  }
  EXPECT_NEAR(result.trajectory.poses[0].x, 20.0, 1e-9);
  EXPECT_GT(result.summary.objective_after, result.summary.objective_before);
}

TEST(PdmRefinerTest, UnavoidableCollisionTriggersTheEmergencyBrake) {
  auto scene = MakeRoad(3.0, 10.0);
  AddAgent(scene.get(), 32.0, 0.0, -8.0, AgentType::kVehicle);  // oncoming in the lane
  PdmRefinerOptions options;
  PdmRefiner refiner(options);
  const RefineResult result = refiner.Refine(RequestOf(*scene));
  EXPECT_EQ(result.summary.winner_name.rfind("emergency_brake", 0), 0u)
      << result.summary.BriefReport();
  const std::vector<double> speeds = result.trajectory.Speeds();
  EXPECT_LT(speeds[15], 3.0);
  options.emergency_brake = false;
  PdmRefiner no_brake(options);
  EXPECT_EQ(no_brake.Refine(RequestOf(*scene)).summary.winner_name.find("emergency_brake"),
            std::string::npos);
}

TEST(PdmRefinerTest, CandidatesCompeteAsRawTrajectoriesAndPaths) {
  auto scene = MakeRoad(8.0, 10.0);
  std::vector<Trajectory> candidates = {scene->sample, scene->sample};
  RefineRequest request = RequestOf(*scene);
  request.candidates = &candidates;
  PdmRefiner refiner(PdmRefinerOptions{});
  const RefineResult result = refiner.Refine(request);
  EXPECT_EQ(result.summary.num_candidates, 21 + 2 * 5 + 2);
}

// A one-lane road, 4 m wide, turning right on an arc of `radius` m about the origin from (0, r).
std::unique_ptr<RoadScene> MakeRightCurve(double speed, double radius) {
  auto scene = MakeRoad(speed, 10.0);
  Lane& lane = scene->map.lanes[0];
  // A straight lead-in from x = -20, then the arc.
  std::vector<Vec2> center = {{-20.0, radius}, {-10.0, radius}},
                    left = {{-20.0, radius + 2.0}, {-10.0, radius + 2.0}},
                    right = {{-20.0, radius - 2.0}, {-10.0, radius - 2.0}};
  for (int i = 0; i <= 60; ++i) {
    const double a = kPi / 2 - i * (kPi / 2) / 60;  // from the top of the circle, clockwise
    const Vec2 u(std::cos(a), std::sin(a));
    center.push_back(radius * u);
    left.push_back((radius + 2.0) * u);
    right.push_back((radius - 2.0) * u);
  }
  lane.centerline = Polyline(center);
  lane.left_boundary = left;
  lane.right_boundary = right;
  scene->map.drivable_area = {lane.AsPolygon()};
  scene->map.BuildIndex();
  scene->input.ego.pose = Pose2{0.0, radius, 0.0};
  scene->sample = testing::RolloutSample(scene->input.ego.pose, speed, 0.0, -1.0 / radius, 31, 0.1);
  return scene;
}

TEST(PdmRefinerTest, PathsAreOrderedByOffsetAfterTheSample) {
  auto scene = MakeRoad(8.0, 10.0);
  PdmRefiner refiner(PdmRefinerOptions{});
  refiner.Refine(RequestOf(*scene));
  const std::vector<PdmProposalScore>& s = refiner.last_scores();
  ASSERT_EQ(s.size(), 21u);
  EXPECT_EQ(s[1].name, "sample_path+0.0m@0.2");
  EXPECT_EQ(s[6].name, "centerline+0.0m@0.2");
  EXPECT_EQ(s[11].name, "sample_path-1.0m@0.2");
  EXPECT_EQ(s[16].name, "sample_path+1.0m@0.2");
}

TEST(PdmRefinerTest, OnACurveOffsetsDoNotWinByCuttingTheCorner) {
  auto scene = MakeRightCurve(8.0, 40.0);
  PdmRefinerOptions plain;
  plain.evasive_offsets = false;
  PdmRefiner argmax(plain);
  const RefineResult cut = argmax.Refine(RequestOf(*scene));
  // PDM's plain argmax: the inner path (right of a right turn) gains centreline progress.
  EXPECT_NE(cut.summary.winner_name.find("-1.0m"), std::string::npos) << cut.summary.winner_name;
  PdmRefiner evasive(PdmRefinerOptions{});
  const RefineResult kept = evasive.Refine(RequestOf(*scene));
  EXPECT_EQ(kept.summary.winner_name.find("1.0m"), std::string::npos) << kept.summary.winner_name;
  EXPECT_LT(kept.summary.objective_after, cut.summary.objective_after);
}

TEST(PdmRefinerTest, AnOffsetPassesAnObstacleThatBlocksHalfTheLane) {
  auto scene = MakeRoad(8.0, 10.0);
  // A parked car across the left half of the lane: the unshifted paths see it as a leader and
  // stop (safe, little progress); the path 1 m to the right passes it.
  AddAgent(scene.get(), 50.0, 1.6, 0.0, AgentType::kStaticObject);
  PdmRefiner refiner(PdmRefinerOptions{});
  const RefineResult result = refiner.Refine(RequestOf(*scene));
  EXPECT_NE(result.summary.winner_name.find("-1.0m"), std::string::npos)
      << result.summary.winner_name;
  const OrientedBox obstacle{Vec2(50.0, 1.6), 0.0, 4.5, 2.0};
  for (const Pose2& pose : result.trajectory.poses) {
    EXPECT_GT(SignedDistance(scene->vehicle.BoxAt(pose), obstacle), 0.0);
  }
}

TEST(PdmRefinerTest, TheWinningProposalIsOutputNotItsTrackedRollout) {
  auto scene = MakeRoad(8.0, 10.0);
  AddAgent(scene.get(), 42.0, 0.0, 0.0, AgentType::kStaticObject);
  PdmRefiner refiner(PdmRefinerOptions{});
  const RefineResult result = refiner.Refine(RequestOf(*scene));
  ASSERT_FALSE(result.summary.returned_input);
  // An IDM proposal lies exactly on its path (here the lane centre, y = 0); a tracked rollout
  // would not start from the path when the ego is off it, but on this road both are y = 0, so
  // check the timing instead: the output has the sample's start time and dt.
  EXPECT_EQ(result.trajectory.start_time, scene->sample.start_time);
  EXPECT_EQ(result.trajectory.dt, scene->sample.dt);
  for (const Pose2& pose : result.trajectory.poses) EXPECT_NEAR(pose.y, 0.0, 1e-9);
}

// The ego has braked at -4 m/s^2 for 2 s and now drives on at 8 m/s in the sample: alone the
// sample is comfortable; read after the driven history its jerk is out of bounds.
TEST(PdmRefinerTest, ComfortHistoryStepsReadTheDrivenStatesBeforeTheRollout) {
  auto scene = MakeRoad(8.0, 10.0);
  for (int k = -20; k <= 0; ++k) {
    EgoState e = scene->input.ego;
    e.time = 0.1 * k;
    e.pose.x = 20.0 + 8.0 * e.time - 0.5 * 3.5 * e.time * e.time;
    e.vx = 8.0 - 4.0 * e.time;
    e.ax = k < 0 ? -4.0 : 0.0;
    scene->input.ego_history.push_back(e);
  }
  scene->input.ego = scene->input.ego_history.back();
  auto sample_comfort = [&](int history_steps) {
    PdmRefinerOptions options;
    options.comfort_history_steps = history_steps;
    PdmRefiner refiner(options);
    refiner.Refine(RequestOf(*scene));
    return refiner.last_scores()[0].comfort;
  };
  EXPECT_EQ(sample_comfort(0), 1.0);
  EXPECT_EQ(sample_comfort(10), 0.0);
  EXPECT_EQ(sample_comfort(100), 0.0);  // longer than the history: all of it
  scene->input.ego_history.clear();     // no history: the rollout alone
  EXPECT_EQ(sample_comfort(10), 1.0);
}

TEST(PdmRefinerTest, InvalidOptionsThrow) {
  PdmRefinerOptions options;
  options.speed_fractions = {0.5, -1.0};
  EXPECT_THROW(PdmRefiner{options}, std::invalid_argument);
  PdmRefinerOptions history;
  history.comfort_history_steps = -1;
  EXPECT_THROW(PdmRefiner{history}, std::invalid_argument);
}

}  // namespace
}  // namespace g2dp
