// Every scenario type generates scenarios that pass validation and really contain their
// situation; the expert is comfortable (nuPlan bounds) outside the imperfect share; agents obey
// red lights; the scene model is complete (boundaries, roadblocks, topology, drivable area); the
// route ends where the map does.
#include <gtest/gtest.h>

#include <algorithm>

#include "scenarios/scenario_checks.h"
#include "scenarios/scenario_generator.h"
#include "scenarios/scenario_types.h"
#include "scenarios/validation.h"

namespace g2dp {
namespace {

std::vector<std::string> AllTypes() {
  std::vector<std::string> types = NuplanScenarioTypes();
  for (const std::string& t : InterplanScenarioTypes()) types.push_back(t);
  return types;
}

class GeneratorTypeTest : public ::testing::TestWithParam<std::string> {};

TEST_P(GeneratorTypeTest, GeneratesValidScenarioWithItsSituation) {
  const std::string type = GetParam();
  GeneratorOptions options;
  options.imperfect_expert_share = 0.0;
  const GeneratedScenario g = GenerateScenario(options, type, "test_" + type, 7);
  const Scenario& sc = g.scenario;
  EXPECT_EQ(sc.type, type);
  EXPECT_EQ(sc.history_frames, 20);
  EXPECT_EQ(sc.num_frames, 171);
  ASSERT_EQ(static_cast<int>(sc.expert_log.size()), sc.num_frames);
  EXPECT_DOUBLE_EQ(sc.ego_initial.pose.x, sc.expert_log[20].pose.x);
  EXPECT_DOUBLE_EQ(sc.expert_log[20].time, 0.0);
  EXPECT_FALSE(sc.HasTag("imperfect_expert"));
  for (const Agent& a : sc.agents) EXPECT_EQ(static_cast<int>(a.states.size()), sc.num_frames);
  EXPECT_TRUE(ValidateScenario(sc).empty());
  EXPECT_TRUE(CheckGeneratedScenario(sc, {}).empty());
  EXPECT_TRUE(RedLightViolations(sc).empty());
  EXPECT_EQ(ComfortViolation(ExpertComfortSeries(sc)), "");
  // Curves are taken within the sampled experts' yaw-rate caps (at most 0.7 rad/s), so that the
  // closed-loop tracker can follow the log.
  for (const EgoState& e : sc.expert_log) EXPECT_LE(std::abs(e.yaw_rate), 0.72) << e.time;
  std::string why;
  EXPECT_TRUE(BuiltinScenarioTypes().Create(type)->check(sc, g.facts, &why)) << why;
  // The scene model: boundaries, roadblocks, topology, drivable area, index built.
  ASSERT_FALSE(sc.map.lanes.empty());
  EXPECT_FALSE(sc.map.drivable_area.empty());
  for (const Lane& lane : sc.map.lanes) {
    EXPECT_GE(lane.left_boundary.size(), 2u);
    EXPECT_GE(lane.right_boundary.size(), 2u);
    EXPECT_GE(lane.roadblock_id, 0);
    EXPECT_GT(lane.speed_limit, 0.0);
    EXPECT_EQ(lane.is_connector, lane.intersection_id >= 0);
    for (int s : lane.successors) {
      const Lane* next = sc.map.FindLane(s);
      ASSERT_NE(next, nullptr);
      EXPECT_TRUE(std::count(next->predecessors.begin(), next->predecessors.end(), lane.id));
      EXPECT_LT((next->centerline.points().front() - lane.centerline.points().back()).norm(), 0.05);
    }
  }
  ASSERT_FALSE(sc.route.lane_ids.empty());
  // The route ends where the map does, so the simulator's route continuation (on by default for
  // recorded routes) shows a planner the same route on every procedural scene.
  EXPECT_EQ(ContinuedRoute(sc.map, sc.route, 1000.0).lane_ids, sc.route.lane_ids);
  // Only the pick-up / drop-off type has the zone layer.
  EXPECT_EQ(!sc.map.pickup_zones.empty(), type == "traversing_pickup_dropoff");
}

INSTANTIATE_TEST_SUITE_P(AllTypes, GeneratorTypeTest, ::testing::ValuesIn(AllTypes()),
                         [](const auto& info) { return info.param; });

TEST(GeneratorSituation, ChecksRejectScenariosWithoutTheSituation) {
  const GeneratorOptions options;
  const GeneratedScenario fast = GenerateScenario(options, "high_magnitude_speed", "fast", 3);
  const GeneratedScenario slow = GenerateScenario(options, "low_magnitude_speed", "slow", 3);
  const auto& types = BuiltinScenarioTypes();
  std::string why;
  EXPECT_FALSE(types.Create("low_magnitude_speed")->check(fast.scenario, fast.facts, &why));
  EXPECT_FALSE(types.Create("high_magnitude_speed")->check(slow.scenario, slow.facts, &why));
  EXPECT_FALSE(types.Create("stopping_with_lead")->check(fast.scenario, fast.facts, &why));
  EXPECT_FALSE(
      types.Create("waiting_for_pedestrian_to_cross")->check(fast.scenario, fast.facts, &why));
  EXPECT_FALSE(types.Create("stationary_in_traffic")->check(fast.scenario, fast.facts, &why));
  EXPECT_FALSE(why.empty());
}

TEST(GeneratorSituation, LaneDropForcesTheLaneChange) {
  GeneratorOptions options;
  options.imperfect_expert_share = 0.0;
  int drops = 0, plain = 0;
  for (int i = 0; i < 12 && (drops < 1 || plain < 1); ++i) {
    const GeneratedScenario g =
        GenerateScenario(options, "changing_lane", "drop_" + std::to_string(i), 11);
    const Scenario& sc = g.scenario;
    if (!sc.HasTag("lane_drop")) {
      EXPECT_EQ(g.facts.dropped_lane_id, -1);
      ++plain;
      continue;
    }
    ++drops;
    const Lane* dropped = sc.map.FindLane(g.facts.dropped_lane_id);
    ASSERT_NE(dropped, nullptr);
    EXPECT_TRUE(dropped->successors.empty());  // the lane ends
    // It tapers: the right boundary meets the left one at the end.
    EXPECT_LT((dropped->left_boundary.back() - dropped->right_boundary.back()).norm(), 0.5);
    // The expert starts on the chain that ends there and finishes in another lane, having changed
    // to the left (the check's neighbour transition) after the start.
    const std::vector<int> at_end = sc.map.LanesContaining(EgoBoxAt(sc, sc.last_frame()).center);
    EXPECT_FALSE(std::count(at_end.begin(), at_end.end(), dropped->id));
    EXPECT_EQ(g.facts.lane_change_direction, 1);
    std::string why;
    EXPECT_TRUE(BuiltinScenarioTypes().Create("changing_lane")->check(sc, g.facts, &why)) << why;
  }
  EXPECT_GE(drops, 1);
  EXPECT_GE(plain, 1);
}

TEST(GeneratorSituation, ImperfectExpertsAreTagged) {
  GeneratorOptions options;
  options.imperfect_expert_share = 1.0;
  const GeneratedScenario g = GenerateScenario(options, "following_lane_with_lead", "imp", 5);
  EXPECT_TRUE(g.scenario.HasTag("imperfect_expert"));
}

TEST(GeneratorChecks, CollisionAndRedLightDetectorsFire) {
  GeneratorOptions options;
  options.imperfect_expert_share = 0.0;
  GeneratedScenario g = GenerateScenario(options, "stopping_with_lead", "coll", 11);
  Scenario sc = g.scenario;
  // Put an agent on top of the ego at frame 30: the overlap check must report it.
  Agent ghost = sc.agents.front();
  ghost.id = 9999;
  ghost.type = AgentType::kVehicle;
  for (AgentState& st : ghost.states) st.valid = false;
  ghost.states[30] = {sc.expert_log[30].pose.x, sc.expert_log[30].pose.y, 0.0, 0.0, 0.0, true};
  sc.agents.push_back(ghost);
  const auto problems = CheckGeneratedScenario(sc, {});
  ASSERT_FALSE(problems.empty());
  EXPECT_NE(problems.front().find("9999"), std::string::npos);
  // A light that is red everywhere, across the ego's path: the ego crosses it.
  TrafficLight light;
  light.id = 77;
  const Pose2 p = sc.expert_log[40].pose;
  light.stop_line_center = AdvanceAlongHeading(p, 6.0).position();
  light.stop_line_heading = p.heading;
  light.states.assign(sc.num_frames, TrafficLightState::kRed);
  sc.map.traffic_lights.push_back(light);
  EXPECT_FALSE(RedLightViolations(sc).empty());
}

}  // namespace
}  // namespace g2dp
