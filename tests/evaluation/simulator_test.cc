// The closed-loop simulator: log replay scores like the expert, determinism, reactive mode, the
// planner input, bad planners, and the log file round trip.
#include "evaluation/simulator.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "evaluation/baseline_planners.h"
#include "tests/evaluation/test_scenes.h"

namespace g2dp {
namespace {

TEST(SimulatorTest, LogReplayTracksExpertAndScoresOne) {
  const Scenario s = testing::StraightScenario(10.0, 40.0, 10.0);
  LogReplayPlanner planner;
  const SimulationResult r = Simulator().RunAndEvaluate(s, planner, SimulationMode::kNonReactive);
  ASSERT_EQ(r.log.steps.size(), 150u);  // 151 iterations, the last not propagated
  for (const SimulationStep& step : r.log.steps) {
    EXPECT_NEAR(step.ego.pose.x, s.expert_log[step.frame].pose.x, 0.05);
    EXPECT_NEAR(step.ego.pose.y, 0.0, 1e-6);
  }
  EXPECT_EQ(r.scores.no_at_fault_collisions, 1.0);
  // The expert route spans all 151 iterations, the ego history 150 samples: 149 m / 150 m.
  EXPECT_NEAR(r.scores.progress_along_route, 149.0 / 150.0, 1e-6);
  EXPECT_EQ(r.scores.ttc_within_bound, 1.0);
  EXPECT_EQ(r.scores.speed_limit_compliance, 1.0);
  EXPECT_EQ(r.scores.comfort, 1.0);
  EXPECT_NEAR(r.scores.score, (5.0 * 149.0 / 150.0 + 11.0) / 16.0, 1e-6);
}

TEST(SimulatorTest, ConstantVelocityRearEndsSlowLead) {
  const Scenario s = testing::StraightScenario(10.0, 30.0, 2.0);
  ConstantVelocityPlanner planner;
  const SimulationResult r = Simulator().RunAndEvaluate(s, planner, SimulationMode::kNonReactive);
  EXPECT_EQ(r.scores.no_at_fault_collisions, 0.0);
  EXPECT_EQ(r.scores.score, 0.0);
}

TEST(SimulatorTest, IdmPlannerFollowsSlowLead) {
  const Scenario s = testing::StraightScenario(10.0, 30.0, 5.0);
  IdmPlanner planner;
  const SimulationResult r = Simulator().RunAndEvaluate(s, planner, SimulationMode::kNonReactive);
  EXPECT_EQ(r.scores.no_at_fault_collisions, 1.0);
  EXPECT_EQ(r.scores.drivable_area_compliance, 1.0);
  EXPECT_GT(r.scores.progress_along_route, 0.4);
}

TEST(SimulatorTest, DeterministicAndReactive) {
  const Scenario s = testing::StraightScenario(10.0, 30.0, 5.0);
  IdmPlanner a, b;
  const SimulationLog la = Simulator().Run(s, a, SimulationMode::kReactive);
  const SimulationLog lb = Simulator().Run(s, b, SimulationMode::kReactive);
  ASSERT_EQ(la.steps.size(), lb.steps.size());
  for (size_t i = 0; i < la.steps.size(); ++i) {
    EXPECT_EQ(la.steps[i].ego.pose.x, lb.steps[i].ego.pose.x);
    ASSERT_EQ(la.steps[i].objects.size(), lb.steps[i].objects.size());
    for (size_t k = 0; k < la.steps[i].objects.size(); ++k) {
      EXPECT_EQ(la.steps[i].objects[k].box.center.x(), lb.steps[i].objects[k].box.center.x());
    }
  }
  // Reactive: the lead is an IDM agent, which speeds up from 5 m/s towards the 15 m/s limit.
  ASSERT_EQ(la.steps.back().objects.size(), 1u);
  EXPECT_GT(la.steps.back().objects[0].speed(), 6.0);
}

class RecordingPlanner : public Planner {
 public:
  std::string_view name() const override { return "recording"; }
  Trajectory Plan(const PlannerInput& input, PlannerReport*) override {
    inputs.push_back(input);
    ConstantVelocityPlanner cv;
    return cv.Plan(input, nullptr);
  }
  std::vector<PlannerInput> inputs;
};

TEST(SimulatorTest, PlannerInputHistory) {
  const Scenario s = testing::StraightScenario(10.0, 30.0, 10.0, 31);
  RecordingPlanner planner;
  Simulator().Run(s, planner, SimulationMode::kNonReactive);
  ASSERT_EQ(planner.inputs.size(), 30u);
  const PlannerInput& first = planner.inputs[0];
  EXPECT_EQ(first.frame, 20);
  EXPECT_EQ(first.ego_history.size(), 21u);
  EXPECT_NEAR(first.ego_history.front().time, -2.0, 1e-12);
  ASSERT_EQ(first.agents.size(), 1u);
  EXPECT_EQ(first.agents[0].history.size(), 21u);
  EXPECT_TRUE(first.agents[0].history.front().valid);
  EXPECT_NEAR(planner.inputs[5].time, 0.5, 1e-12);
}

class BrokenPlanner : public Planner {
 public:
  std::string_view name() const override { return "broken"; }
  Trajectory Plan(const PlannerInput&, PlannerReport*) override { return Trajectory{}; }
};

TEST(SimulatorTest, UnusablePlanIsAnError) {
  const Scenario s = testing::StraightScenario();
  BrokenPlanner planner;
  try {
    Simulator().Run(s, planner, SimulationMode::kNonReactive);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("broken"), std::string::npos);
  }
}

TEST(SimulationLogTest, JsonAndGzipRoundTrip) {
  const Scenario s = testing::StraightScenario(10.0, 30.0, 10.0, 21);
  LogReplayPlanner planner;
  const SimulationLog log = Simulator().Run(s, planner, SimulationMode::kReactive);
  for (const std::string path : {std::string(::testing::TempDir()) + "/log.json",
                                 std::string(::testing::TempDir()) + "/log.json.gz"}) {
    WriteSimulationLog(log, path);
    const SimulationLog back = ReadSimulationLog(path);
    ASSERT_EQ(back.steps.size(), log.steps.size());
    EXPECT_EQ(back.mode, SimulationMode::kReactive);
    EXPECT_EQ(back.steps[3].ego.pose.x, log.steps[3].ego.pose.x);
    EXPECT_EQ(back.steps[3].objects.size(), log.steps[3].objects.size());
    EXPECT_EQ(back.steps[3].plan.poses.size(), log.steps[3].plan.poses.size());
    std::remove(path.c_str());
  }
  EXPECT_THROW(SimulationLogFromJson(nlohmann::json{{"format", "x"}}, "bad.json"),
               SimulationLogError);
  EXPECT_THROW(ReadSimulationLog("/nonexistent/log.json"), SimulationLogError);
}

}  // namespace
}  // namespace g2dp
