// Semantic scenario checks (scenarios/validation.h) on the hand-made scene and broken variants.
#include <gtest/gtest.h>

#include "scenarios/validation.h"
#include "tests/scenarios/test_scenes_util.h"

namespace g2dp {
namespace {

using testing_util::MakeRichScenario;

// True when exactly one problem was found and it contains `text`.
::testing::AssertionResult OneProblem(const std::vector<std::string>& problems,
                                      const std::string& text) {
  if (problems.size() == 1 && problems[0].find(text) != std::string::npos) {
    return ::testing::AssertionSuccess();
  }
  auto result = ::testing::AssertionFailure() << problems.size() << " problems:";
  for (const std::string& p : problems) result << " [" << p << "]";
  return result << " (expected one containing '" << text << "')";
}

TEST(ScenarioValidationTest, RichSceneIsValid) {
  EXPECT_EQ(ValidateScenario(MakeRichScenario()), std::vector<std::string>{});
}

TEST(ScenarioValidationTest, OverlapsAtTheStart) {
  Scenario s = MakeRichScenario();
  AgentState& car = s.agents[0].states[s.start_frame()];
  car.x = 12.0;
  car.y = -2.0;  // on top of the ego
  EXPECT_TRUE(OneProblem(ValidateScenario(s), "ego overlaps vehicle 101"));
  s = MakeRichScenario();
  s.agents[2].states[s.start_frame()] = s.agents[0].states[s.start_frame()];  // bicycle on car
  EXPECT_TRUE(OneProblem(ValidateScenario(s), "vehicle 101 overlaps bicycle 103"));
  // Touching within the tolerance is not an overlap; pedestrians in a group may overlap.
  s = MakeRichScenario();
  s.agents[0].states[s.start_frame()].y = -1.75 - 1.1485 - 0.95 + 0.03;
  s.agents[0].states[s.start_frame()].x = 11.461;
  EXPECT_EQ(ValidateScenario(s), std::vector<std::string>{});
  Agent twin = s.agents[1];
  twin.id = 105;
  s.agents.push_back(twin);
  EXPECT_EQ(ValidateScenario(s), std::vector<std::string>{});
}

TEST(ScenarioValidationTest, OffTheDrivableArea) {
  Scenario s = MakeRichScenario();
  s.ego_initial.pose.y = 20.0;
  s.expert_log.clear();
  const std::vector<std::string> problems = ValidateScenario(s);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("ego is off the drivable area"), std::string::npos);
  EXPECT_NE(problems[1].find("from the first route lane"), std::string::npos);

  s = MakeRichScenario();  // a pedestrian on the walkway is fine, off everything it is not
  s.agents[1].states[s.start_frame()].y = -30.0;
  EXPECT_TRUE(OneProblem(ValidateScenario(s), "pedestrian 102 is off the drivable area"));
  s = MakeRichScenario();
  s.agents[0].states[s.start_frame()].y = -8.5;  // a car on the walkway
  EXPECT_TRUE(OneProblem(ValidateScenario(s), "vehicle 101 is off"));
  s = MakeRichScenario();
  s.agents[3].states[s.start_frame()].y = -40.0;  // static objects may be anywhere
  EXPECT_EQ(ValidateScenario(s), std::vector<std::string>{});
}

TEST(ScenarioValidationTest, RouteConnectivity) {
  Scenario s = MakeRichScenario();
  s.route.lane_ids = {1, 4};
  EXPECT_TRUE(OneProblem(ValidateScenario(s), "route lanes 1 -> 4 are not connected"));
  s.route.lane_ids = {1, 2, 6, 5};  // a lane change then straight on is connected
  EXPECT_EQ(ValidateScenario(s), std::vector<std::string>{});
  s.route.lane_ids = {};
  EXPECT_TRUE(OneProblem(ValidateScenario(s), "route is empty"));
  s.route.lane_ids = {1, 3, 3};
  EXPECT_EQ(ValidateScenario(s).size(), 2u);  // named twice, and 3 -> 3 is no connection
  s.route.lane_ids = {1, 99};
  EXPECT_TRUE(OneProblem(ValidateScenario(s), "route lane 99 is not in the map"));
}

TEST(ScenarioValidationTest, ExpertLogConsistency) {
  Scenario s = MakeRichScenario();
  s.ego_initial.pose.x += 0.5;
  EXPECT_TRUE(OneProblem(ValidateScenario(s), "differs from ego_initial (0.500 m)"));
  s = MakeRichScenario();
  s.expert_log[12].time += 0.05;
  EXPECT_TRUE(OneProblem(ValidateScenario(s), "expert log time at frame 12"));
}

TEST(ScenarioValidationTest, ProblemsCarryKindAndEgoInvolvement) {
  Scenario s = MakeRichScenario();
  s.agents[0].states[s.start_frame()].x = 12.0;
  s.agents[0].states[s.start_frame()].y = -2.0;   // on the ego
  s.agents[1].states[s.start_frame()].y = -30.0;  // pedestrian off everything
  const std::vector<ScenarioProblem> problems = FindScenarioProblems(s);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0].kind, ProblemKind::kOverlap);
  EXPECT_TRUE(problems[0].involves_ego);
  EXPECT_EQ(problems[1].kind, ProblemKind::kOffRoad);
  EXPECT_FALSE(problems[1].involves_ego);
  EXPECT_EQ(ValidateScenario(s).size(), 2u);
}

TEST(ScenarioValidationTest, OptionsValidation) {
  ValidationOptions options;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error));
  options.max_start_offset_from_route = 0.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_FALSE(error.empty());
}

}  // namespace
}  // namespace g2dp
