// One planning context per call: a guided planner and the refiner wrapped around it read the same
// EnergyContext, so grid guidance with a grid term in the refiner's objective predicts occupancy
// once per planning call; the context builds only what its consumers declared; its options live
// in one place (the planner file); named planners are the files of the guidance folder.
#include "experiments/assembly/planning_context.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "experiments/assembly/guided_planner_factory.h"
#include "experiments/assembly/planner_registry.h"
#include "experiments/assembly/refined_planner.h"
#include "tests/experiments/guided_test_util.h"

namespace g2dp {
namespace {

namespace fs = std::filesystem;
using guided_testing::CheckpointOverrides;
using guided_testing::SharedInput;
using guided_testing::SharedScenario;

class PlanningContextTest : public ::testing::Test {
 protected:
  void SetUp() override {
    guided_testing::UseSourceGuidanceConfigs();
    ::setenv("G2DP_REFINE_CONFIG_DIR",
             (std::string(G2DP_SOURCE_DIR) + "/experiments/configs").c_str(), 1);
  }
};

// The ipopt refiner of the shipped file with `terms` as its objective's energy terms.
ConfigNode IpoptWithTerms(const std::string& terms) {
  ConfigNode overrides;
  overrides.ApplyOverride("energy.terms=" + terms);
  return RefinerConfig("ipopt", overrides);
}

TEST_F(PlanningContextTest, GridGuidanceAndGridRefinerPredictOncePerCall) {
  auto guided = MakeGuidedPlanner("grid", GuidedPlannerConfig("grid", CheckpointOverrides("grid")));
  const std::shared_ptr<PlanningContext> context = guided->planning_context();
  auto planner = WrapWithRefiner(
      std::move(guided),
      IpoptWithTerms("[{name: grid, weight: 1.0}, {name: drivable_area, weight: 10.0}]"));
  EXPECT_EQ(context->needs().ToString(), "cost_volume, map");
  planner->Reset(SharedScenario());
  PlannerInput input = SharedInput();
  PlannerReport report;
  planner->Plan(input, &report);
  EXPECT_EQ(context->predictions(), 1) << report.summary;
  EXPECT_EQ(context->builds(), 1);
  EXPECT_NE(report.summary.find("grid="), std::string::npos) << report.summary;  // per-term
  // The next call (a new frame) predicts once more, not twice (or reuses the prediction when
  // the shipped file's cost_volume.refresh_calls > 1).
  input.frame += 1;
  input.time += 0.1;
  planner->Plan(input, nullptr);
  EXPECT_EQ(context->predictions(), context->options().cost_volume.refresh_calls > 1 ? 1 : 2);
  EXPECT_EQ(context->builds(), 2);
}

// cost_volume.refresh_calls = 3: calls 1 and 4 predict, 2 and 3 reuse call 1's prediction; a new
// scenario (Reset) predicts again.
TEST_F(PlanningContextTest, RefreshCallsPredictsEveryKthCallAndAfterReset) {
  ConfigNode overrides = CheckpointOverrides("grid");
  overrides.ApplyOverride("cost_volume.refresh_calls=3");
  auto planner = MakeGuidedPlanner("grid", GuidedPlannerConfig("grid", overrides));
  const std::shared_ptr<PlanningContext> context = planner->planning_context();
  planner->Reset(SharedScenario());
  PlannerInput input = SharedInput();
  const int expected[] = {1, 1, 1, 2, 2};
  for (int call = 0; call < 5; ++call) {
    planner->Plan(input, nullptr);
    EXPECT_EQ(context->predictions(), expected[call]) << call;
    EXPECT_EQ(context->cost_volume_builder()->last_reused(), call % 3 != 0) << call;
    input.frame += 1;
    input.time += 0.1;
  }
  planner->Reset(SharedScenario());
  planner->Plan(input, nullptr);
  EXPECT_EQ(context->predictions(), 3);
}

TEST_F(PlanningContextTest, ABadRefreshCallsIsAnErrorNamingTheKey) {
  ConfigNode overrides = CheckpointOverrides("grid");
  overrides.ApplyOverride("cost_volume.refresh_calls=0");
  try {
    MakeGuidedPlanner("grid", GuidedPlannerConfig("grid", overrides));
    FAIL() << "refresh_calls 0 was accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cost_volume"), std::string::npos) << what;
    EXPECT_NE(what.find("refresh_calls must be >= 1, got 0"), std::string::npos) << what;
  }
}

TEST_F(PlanningContextTest, TheSameCallGetsTheSameContextAndANewCallANewOne) {
  ConfigNode node = ConfigNode::FromString(
      "{occupancy: constant_velocity, cost_volume: {refresh_calls: 1}}");  // predict every call
  PlanningContext context(ReadOptions<PlanningContextOptions>(node), node);
  ContextNeeds needs;
  needs.cost_volume = needs.map = true;
  context.Require(needs, "test");
  PlannerInput input = SharedInput();
  const EnergyContext* first = &context.For(input);
  const CostVolume* volume = first->cost_volume.get();
  ASSERT_NE(volume, nullptr);
  EXPECT_EQ(&context.For(input), first);
  EXPECT_EQ(context.For(input).cost_volume.get(), volume);
  EXPECT_EQ(context.predictions(), 1);
  input.time += 0.1;
  context.For(input);
  EXPECT_EQ(context.predictions(), 2);
  context.Reset();
  context.For(input);
  EXPECT_EQ(context.predictions(), 3);
}

TEST_F(PlanningContextTest, BuildsOnlyWhatIsNeededAndReadsTheLogOnlyForOracleTerms) {
  ConfigNode node = ConfigNode::FromString("{}");
  PlanningContext context(ReadOptions<PlanningContextOptions>(node), node);
  const PlannerInput input = SharedInput();
  ASSERT_NE(input.scenario, nullptr);
  const EnergyContext& bare = context.For(input);
  EXPECT_EQ(bare.cost_volume, nullptr);
  EXPECT_EQ(bare.map, nullptr);
  EXPECT_EQ(bare.predicted_futures, nullptr);
  EXPECT_EQ(bare.oracle_futures, nullptr);

  PlanningContext predicted(ReadOptions<PlanningContextOptions>(node), node);
  ContextNeeds needs;
  needs.predicted_futures = true;
  predicted.Require(needs, "test");
  ASSERT_NE(predicted.For(input).predicted_futures, nullptr);
  EXPECT_FALSE(predicted.For(input).predicted_futures->empty());
  EXPECT_EQ(predicted.For(input).oracle_futures, nullptr);

  PlanningContext oracle(ReadOptions<PlanningContextOptions>(node), node);
  needs.oracle_futures = true;
  oracle.Require(needs, "test");
  ASSERT_NE(oracle.For(input).oracle_futures, nullptr);
  EXPECT_FALSE(oracle.For(input).oracle_futures->empty());
}

TEST_F(PlanningContextTest, ACostVolumeWithoutAPredictorIsAnErrorNamingTheField) {
  ConfigNode node = ConfigNode::FromString("occupancy: none", "planner.yaml");
  PlanningContext context(ReadOptions<PlanningContextOptions>(node), node);
  ContextNeeds needs;
  needs.cost_volume = true;
  try {
    context.Require(needs, "refiner.energy.terms");
    FAIL() << "a cost volume without a predictor was accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("planner.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("occupancy"), std::string::npos) << what;
    EXPECT_NE(what.find("refiner.energy.terms"), std::string::npos) << what;
  }
}

TEST_F(PlanningContextTest, TheRefinerReadsThePlannersContextConfiguredInThePlannerFile) {
  // Context options beside a guided planner are an error that points to the planner file.
  auto grid = BuiltinPlannerRegistry().Create("grid", CheckpointOverrides("grid"));
  ConfigNode second_predictor;
  second_predictor.ApplyOverride("energy.occupancy=unet");
  second_predictor.ApplyOverride("energy.terms=[{name: grid}]");
  try {
    WrapWithRefiner(std::move(grid), RefinerConfig("ipopt", second_predictor));
    FAIL() << "a second predictor for the refiner was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("planner.occupancy"), std::string::npos) << e.what();
  }
  // unguided has no predictor: a grid term in its refiner needs planner.occupancy.
  EXPECT_THROW(
      WrapWithRefiner(BuiltinPlannerRegistry().Create("unguided", CheckpointOverrides("unguided")),
                      IpoptWithTerms("[{name: grid}]")),
      ConfigError);
  ConfigNode with_occupancy = CheckpointOverrides("unguided");
  with_occupancy.ApplyOverride("occupancy=constant_velocity");
  auto refined = WrapWithRefiner(BuiltinPlannerRegistry().Create("unguided", with_occupancy),
                                 IpoptWithTerms("[{name: grid}]"));
  refined->Reset(SharedScenario());
  PlannerReport report;
  refined->Plan(SharedInput(), &report);
  EXPECT_NE(report.summary.find("grid="), std::string::npos) << report.summary;
  // Around a planner without a context the refiner's node configures one.
  auto idm = BuiltinPlannerRegistry().Create("idm", ConfigNode());
  ConfigNode own;
  own.ApplyOverride("energy.occupancy=constant_velocity");
  own.ApplyOverride("energy.terms=[{name: grid}]");
  EXPECT_NO_THROW(WrapWithRefiner(std::move(idm), RefinerConfig("ipopt", own)));
}

TEST_F(PlanningContextTest, NamedPlannersAreTheFilesOfTheGuidanceFolder) {
  const fs::path dir = fs::temp_directory_path() / ("g2dp_named_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(std::string(G2DP_SOURCE_DIR) + "/experiments/configs/guidance/unguided.yaml",
                dir / "my_variant.yaml");
  ::setenv("G2DP_GUIDANCE_CONFIG_DIR", dir.c_str(), 1);
  const PlannerRegistry registry = BuiltinPlannerRegistry();
  EXPECT_TRUE(registry.Contains("my_variant"));
  EXPECT_FALSE(registry.Contains("grid"));
  EXPECT_TRUE(registry.Contains("idm"));
  auto planner = registry.Create("my_variant", CheckpointOverrides("unguided"));
  EXPECT_EQ(planner->name(), "my_variant");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace g2dp
