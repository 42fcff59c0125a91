// docs/extending.md's worked example used from YAML alone: the pedestrian_clearance term in a
// guidance config (experiments/configs/guidance/grid_pedestrian.yaml, a planner because it is a
// file of that folder) and in the ipopt refiner's objective (refiner.energy.terms).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "experiments/assembly/guided_planner_factory.h"
#include "experiments/assembly/planner_registry.h"
#include "experiments/assembly/refined_planner.h"
#include "tests/experiments/guided_test_util.h"

namespace g2dp {
namespace {

// The shared input with a pedestrian standing 6 m ahead of the ego, 1.5 m to its left.
PlannerInput InputWithPedestrian() {
  PlannerInput input = guided_testing::SharedInput();
  ObservedAgent pedestrian;
  pedestrian.id = 9999;
  pedestrian.type = AgentType::kPedestrian;
  pedestrian.length = pedestrian.width = 0.6;
  const Pose2 at = ToGlobal(input.ego.pose, Pose2{6.0, 1.5, 0.0});
  AgentState state;
  state.x = at.x;
  state.y = at.y;
  state.heading = at.heading;
  state.valid = true;
  pedestrian.history = {state};
  input.agents.push_back(pedestrian);
  return input;
}

TEST(PedestrianClearanceTest, GuidanceConfigAndIpoptRefinerUseItFromYaml) {
  guided_testing::UseSourceGuidanceConfigs();
  ::setenv("G2DP_REFINE_CONFIG_DIR",
           (std::string(G2DP_SOURCE_DIR) + "/experiments/configs").c_str(), 1);
  const PlannerInput input = InputWithPedestrian();

  // Guidance: the named file plans, and its energy holds the term.
  auto guided = MakeGuidedPlanner(
      "grid_pedestrian", GuidedPlannerConfig("grid_pedestrian", guided_testing::CheckpointOverrides(
                                                                    "grid_pedestrian")));
  EXPECT_EQ(guided->planning_context()->needs().ToString(), "cost_volume, predicted_futures");
  guided->Reset(guided_testing::SharedScenario());
  const GuidanceSnapshot snapshot = guided->Snapshot(input);
  EXPECT_TRUE(std::isfinite(snapshot.guided_energy));
  EXPECT_TRUE(std::isfinite(snapshot.unguided_energy));

  // The ipopt refiner's objective, from refiner.energy.terms.
  ConfigNode refiner;
  refiner.ApplyOverride(
      "energy.terms=[{name: drivable_area, weight: 10.0}, {name: pedestrian_clearance, weight: "
      "5.0, options: {margin: 1.5}}]");
  auto planner = WrapWithRefiner(
      BuiltinPlannerRegistry().Create("unguided", guided_testing::CheckpointOverrides("unguided")),
      RefinerConfig("ipopt", refiner));
  planner->Reset(guided_testing::SharedScenario());
  PlannerReport report;
  const Trajectory plan = planner->Plan(input, &report);
  ASSERT_GE(plan.size(), 2);
  EXPECT_NE(report.summary.find("pedestrian_clearance="), std::string::npos) << report.summary;
  EXPECT_NE(report.summary.find("drivable_area="), std::string::npos) << report.summary;
}

}  // namespace
}  // namespace g2dp
