// The closed-loop simulator: log replay scores like the expert, determinism, reactive mode, the
// planner input, bad planners, and the log file round trip.
#include "evaluation/simulator.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <stdexcept>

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

// A start with the log's steering: nuPlan's initial state drops steering angle, steering rate,
// yaw rate and yaw acceleration (its database loader builds the ego with tire_steering_angle 0
// and the default angular velocity / acceleration / steering rate 0) and keeps the rest.
Scenario SteeringStart() {
  Scenario s = testing::StraightScenario(10.0, 40.0, 10.0);
  s.ego_initial.ax = 0.7;
  s.ego_initial.ay = 0.3;
  s.ego_initial.steering_angle = 0.05;
  s.ego_initial.steering_rate = 0.02;
  s.ego_initial.yaw_rate = 0.16;
  s.ego_initial.yaw_acceleration = 0.1;
  return s;
}

TEST(InitialEgoStateTest, NuplanZeroesSteeringAndYawKeepsPoseSpeedAcceleration) {
  const Scenario s = SteeringStart();
  const EgoState e = InitialEgoState(s, "nuplan");
  EXPECT_EQ(e.steering_angle, 0.0);
  EXPECT_EQ(e.steering_rate, 0.0);
  EXPECT_EQ(e.yaw_rate, 0.0);
  EXPECT_EQ(e.yaw_acceleration, 0.0);
  EXPECT_EQ(e.pose.x, s.ego_initial.pose.x);
  EXPECT_EQ(e.vx, s.ego_initial.vx);
  EXPECT_EQ(e.ax, 0.7);
  EXPECT_EQ(e.ay, 0.3);
  EXPECT_EQ(e.time, 0.0);
  const EgoState log = InitialEgoState(s, "log");
  EXPECT_EQ(log.steering_angle, 0.05);
  EXPECT_EQ(log.yaw_rate, 0.16);
  EXPECT_THROW(InitialEgoState(s, "logged"), std::invalid_argument);
}

TEST(InitialEgoStateTest, SimulatorStartsFromTheChosenState) {
  const Scenario s = SteeringStart();
  LogReplayPlanner planner;
  const SimulationLog nuplan = Simulator().Run(s, planner, SimulationMode::kNonReactive);
  EXPECT_EQ(nuplan.steps.front().ego.steering_angle, 0.0);
  EXPECT_EQ(nuplan.steps.front().ego.yaw_rate, 0.0);
  SimulatorOptions options;
  options.initial_state = "log";
  const SimulationLog log = Simulator(options).Run(s, planner, SimulationMode::kNonReactive);
  EXPECT_EQ(log.steps.front().ego.steering_angle, 0.05);
  // The log's steering turns the ego at the start; nuPlan's start does not.
  EXPECT_GT(log.steps[1].ego.pose.heading, 1e-4);
  EXPECT_NEAR(nuplan.steps[1].ego.pose.heading, 0.0, 1e-9);
  options.initial_state = "logged";
  EXPECT_THROW(Simulator{options}, std::invalid_argument);
}

// Without an expert log (CommonRoad) the route from the start to the goal is the expert's path.
Scenario WithoutExpertLog(double speed, double goal_x) {
  Scenario s = testing::StraightScenario(speed, 0.0, 0.0);
  s.expert_log.clear();
  s.route.goal = {goal_x, 0.0, 0.0};
  return s;
}

TEST(RouteReferenceTest, SpansTheRouteFromStartToGoalAcrossLanes) {
  Scenario s = WithoutExpertLog(10.0, 120.0);
  s.map.lanes = {testing::StraightLane(1, -100.0, 50.0, 0.0, 0, 15.0),
                 testing::StraightLane(2, 50.0, 400.0, 0.0, 1, 15.0)};
  s.map.lanes[0].successors = {2};
  s.map.lanes[1].predecessors = {1};
  s.map.BuildIndex();
  s.route.lane_ids = {1, 2};
  const std::vector<Vec2> c = RouteReferenceCenters(s, 0.5);
  const double offset = s.ego_vehicle.rear_axle_to_center();
  ASSERT_GE(c.size(), 2u);
  EXPECT_NEAR(c.front().x(), offset, 1e-9);
  EXPECT_NEAR(c.back().x(), 120.0 + offset, 1e-9);
  double length = 0.0;
  for (size_t i = 1; i < c.size(); ++i) {
    const double step = (c[i] - c[i - 1]).norm();
    EXPECT_LE(step, 0.5 + 1e-9) << i;
    EXPECT_GT(c[i].x(), c[i - 1].x()) << i;
    length += step;
  }
  EXPECT_NEAR(length, 120.0, 1e-6);
  EXPECT_EQ(ExpertCenters(s, 151).size(), c.size());
}

TEST(RouteReferenceTest, GoalBehindTheStartGivesOnlyTheStart) {
  EXPECT_EQ(RouteReferenceCenters(WithoutExpertLog(10.0, -20.0)).size(), 1u);
  Scenario no_route = WithoutExpertLog(10.0, 50.0);
  no_route.route.lane_ids.clear();
  EXPECT_TRUE(RouteReferenceCenters(no_route).empty());
  no_route.route.lane_ids = {99};
  EXPECT_THROW(RouteReferenceCenters(no_route), std::invalid_argument);
}

TEST(RouteReferenceTest, StandingStillWithoutLogMakesNoProgress) {
  // The expert goes 100 m to the goal; an ego that stands still made no progress: ratio
  // max(G, 2) / max(E, 2) = 2 / 100 (it scored 1 before the route stood in for the missing log).
  // One at 10 m/s reaches the goal.
  const Scenario still = WithoutExpertLog(0.0, 100.0);
  ConstantVelocityPlanner planner;
  const SimulationResult r0 =
      Simulator().RunAndEvaluate(still, planner, SimulationMode::kNonReactive);
  EXPECT_NEAR(r0.scores.progress_along_route, 2.0 / 100.0, 1e-6);
  EXPECT_EQ(r0.scores.making_progress, 0.0);
  EXPECT_EQ(r0.scores.score, 0.0);
  const Scenario moving = WithoutExpertLog(10.0, 100.0);
  const SimulationResult r1 =
      Simulator().RunAndEvaluate(moving, planner, SimulationMode::kNonReactive);
  EXPECT_EQ(r1.scores.progress_along_route, 1.0);
  EXPECT_EQ(r1.scores.making_progress, 1.0);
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

// Records the route each call is shown (the pointer does not outlive the run).
class RouteRecordingPlanner : public Planner {
 public:
  std::string_view name() const override { return "route_recording"; }
  Trajectory Plan(const PlannerInput& input, PlannerReport*) override {
    routes.push_back(input.route->lane_ids);
    return ConstantVelocityPlanner().Plan(input, nullptr);
  }
  std::vector<std::vector<int>> routes;
};

// The straight road with a lane 3 that continues lane 1 east of its end.
Scenario StraightScenarioWithContinuation() {
  Scenario s = testing::StraightScenario(10.0, 30.0, 10.0, 31);
  Lane next = *s.map.FindLane(1);
  next.id = 3;
  const Vec2 end = next.centerline.points().back();
  next.centerline = Polyline({end, end + Vec2(100.0, 0.0)});
  next.left_boundary.clear();
  next.right_boundary.clear();
  next.successors.clear();
  next.left_neighbor = next.right_neighbor = -1;
  for (Lane& lane : s.map.lanes) {
    if (lane.id == 1) lane.successors = {3};
  }
  s.map.lanes.push_back(next);
  s.map.BuildIndex();
  return s;
}

TEST(SimulatorTest, RouteContinuationChangesWhatThePlannerSeesNotTheMetrics) {
  const Scenario s = StraightScenarioWithContinuation();
  RouteRecordingPlanner as_recorded, continued;
  SimulatorOptions options;
  EXPECT_EQ(options.route_continuation, 200.0);  // the default
  options.route_continuation = 0.0;
  const SimulationResult a =
      Simulator(options).RunAndEvaluate(s, as_recorded, SimulationMode::kNonReactive);
  options.route_continuation = 50.0;
  const SimulationResult b =
      Simulator(options).RunAndEvaluate(s, continued, SimulationMode::kNonReactive);
  ASSERT_EQ(continued.routes.size(), 30u);
  EXPECT_EQ(as_recorded.routes.front(), (std::vector<int>{1}));
  EXPECT_EQ(continued.routes.front(), (std::vector<int>{1, 3}));
  EXPECT_EQ(continued.routes.back(), (std::vector<int>{1, 3}));
  EXPECT_EQ(s.route.lane_ids, (std::vector<int>{1}));  // the scenario keeps its route
  EXPECT_DOUBLE_EQ(a.scores.score, b.scores.score);
  EXPECT_DOUBLE_EQ(a.scores.progress_along_route, b.scores.progress_along_route);
}

TEST(SimulatorTest, NegativeRouteContinuationIsRejectedByName) {
  SimulatorOptions options;
  options.route_continuation = -1.0;
  try {
    Simulator{options};
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("route_continuation"), std::string::npos) << e.what();
  }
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
  for (const std::string& path : {std::string(::testing::TempDir()) + "/log.json",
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
