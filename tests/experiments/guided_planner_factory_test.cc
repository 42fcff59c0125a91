// The guided planners from experiments/configs/guidance: every named file builds a planner that
// plans (randomly initialised checkpoints), the model families' checkpoint paths match what the
// denoiser configs write, a missing checkpoint names its path and command, dotted overrides reach
// GuidanceOptions (and the plan: scale 0 or a window outside the solver steps equals unguided bit
// for bit), and unknown keys / terms are errors naming the near miss.
#include "experiments/assembly/guided_planner_factory.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "guidance/guidance_strategy.h"
#include "tests/experiments/guided_test_util.h"

namespace g2dp {
namespace {

using guided_testing::CheckpointOverrides;
using guided_testing::SharedInput;
using guided_testing::SharedScenario;

const char* const kNames[] = {"unguided", "grid", "grid_dagger", "sparse_oracle",
                              "sparse_predicted"};

class GuidedPlannerFactoryTest : public ::testing::Test {
 protected:
  void SetUp() override { guided_testing::UseSourceGuidanceConfigs(); }
};

std::string ErrorOf(const std::string& planner, const ConfigNode& overrides) {
  try {
    BuiltinPlannerRegistry().Create(planner, overrides);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

bool SamePoses(const Trajectory& a, const Trajectory& b) {
  if (a.size() != b.size()) return false;
  for (int k = 0; k < a.size(); ++k) {
    if (a.poses[k].x != b.poses[k].x || a.poses[k].y != b.poses[k].y ||
        a.poses[k].heading != b.poses[k].heading) {
      return false;
    }
  }
  return true;
}

// Every file of experiments/configs/guidance (the named planners), including any added later.
std::vector<std::string> NamedConfigs() {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(GuidanceConfigDir())) {
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  return names;
}

TEST_F(GuidedPlannerFactoryTest, EveryNamedConfigBuildsAPlannerThatPlans) {
  const PlannerRegistry registry = BuiltinPlannerRegistry();
  const PlannerInput input = SharedInput();
  const std::vector<std::string> names = NamedConfigs();
  for (const char* name : kNames) {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  }
  for (const std::string& name : names) {
    ASSERT_TRUE(registry.Contains(name)) << name;
    std::unique_ptr<Planner> planner = registry.Create(name, CheckpointOverrides(name));
    EXPECT_EQ(planner->name(), name);
    planner->Reset(SharedScenario());
    PlannerReport report;
    const Trajectory plan = planner->Plan(input, &report);
    ASSERT_EQ(plan.size(), 31) << name;
    EXPECT_NEAR(plan.poses[0].x, input.ego.pose.x, 1e-6) << name;
    EXPECT_NEAR(plan.poses[0].y, input.ego.pose.y, 1e-6) << name;
    for (const Pose2& p : plan.poses) {
      ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.heading)) << name;
    }
    EXPECT_NE(report.summary.find(std::string("guidance=") + name), std::string::npos)
        << report.summary;
  }
}

TEST_F(GuidedPlannerFactoryTest, CheckpointPathsMatchTheDenoiserConfigs) {
  const std::string configs = G2DP_SOURCE_DIR "/experiments/configs/";
  const auto output_dir = [&](const std::string& file) {
    return ConfigNode::FromFile(configs + file).yaml()["output_dir"].as<std::string>();
  };
  const auto model = [&](const std::string& planner) {
    return ConfigNode::FromFile(configs + "guidance/" + planner + ".yaml")
        .yaml()["model"]
        .as<std::string>();
  };
  EXPECT_EQ(DefaultDenoiserCheckpoint(model("grid")), output_dir("denoiser.yaml"));
  EXPECT_EQ(DefaultDenoiserCheckpoint(model("grid_dagger")), output_dir("denoiser_dagger.yaml"));
  for (const char* name : kNames) {
    if (std::string(name) != "grid_dagger") {
      EXPECT_EQ(model(name), "g2dp") << name;
    }
  }
}

// Runs in an empty folder, so the default checkpoints/ paths do not exist whatever the caller's
// working directory holds.
class MissingCheckpointTest : public GuidedPlannerFactoryTest {
 protected:
  void SetUp() override {
    GuidedPlannerFactoryTest::SetUp();
    previous_ = std::filesystem::current_path();
    std::filesystem::current_path(guided_testing::TempDir("g2dp_no_checkpoints"));
  }
  void TearDown() override { std::filesystem::current_path(previous_); }
  std::filesystem::path previous_;
};

TEST_F(MissingCheckpointTest, ErrorNamesThePathAndTheCommand) {
  ConfigNode dagger;
  dagger.ApplyOverride("occupancy_options.unet.checkpoint=" +
                       guided_testing::SharedCheckpoints().unet);
  const std::string error = ErrorOf("grid_dagger", dagger);
  EXPECT_NE(error.find("checkpoints/denoiser_dagger"), std::string::npos) << error;
  EXPECT_NE(error.find("g2dp train denoiser --config experiments/configs/denoiser_dagger.yaml"),
            std::string::npos)
      << error;
  const std::string unguided = ErrorOf("unguided", ConfigNode());
  EXPECT_NE(unguided.find("checkpoints/denoiser_g2dp"), std::string::npos) << unguided;
  EXPECT_NE(unguided.find("--config experiments/configs/denoiser.yaml`"), std::string::npos)
      << unguided;
  ConfigNode elsewhere;
  elsewhere.ApplyOverride("diffusion.checkpoint=/nonexistent/den");
  const std::string named = ErrorOf("sparse_predicted", elsewhere);
  EXPECT_NE(named.find("'/nonexistent/den'"), std::string::npos) << named;
  EXPECT_NE(named.find("output_dir=/nonexistent/den"), std::string::npos) << named;
}

// A checkpoint folder that holds only a training record (its README, no weights) is named as such;
// one without a README may still be training.
TEST_F(MissingCheckpointTest, ErrorTellsARecordWithoutWeightsFromATrainingInProgress) {
  namespace fs = std::filesystem;
  fs::create_directories("record");
  std::ofstream("record/README.md") << "# a training record\n";
  fs::create_directories("training");
  std::ofstream("training/loss.csv") << "step,loss\n";
  ConfigNode record;
  record.ApplyOverride("diffusion.checkpoint=record");
  const std::string record_error = ErrorOf("unguided", record);
  EXPECT_NE(record_error.find("holds the training record; its weights are not committed"),
            std::string::npos)
      << record_error;
  EXPECT_NE(record_error.find("output_dir=record"), std::string::npos) << record_error;
  ConfigNode training;
  training.ApplyOverride("diffusion.checkpoint=training");
  const std::string training_error = ErrorOf("unguided", training);
  EXPECT_NE(training_error.find("training may still be running"), std::string::npos)
      << training_error;
  EXPECT_EQ(training_error.find("training record"), std::string::npos) << training_error;
}

TEST_F(GuidedPlannerFactoryTest, DottedOverridesReachGuidanceOptions) {
  ConfigNode overrides = CheckpointOverrides("grid");
  overrides.ApplyOverrides({"guidance.scale=0.8", "guidance.window=[6,9]"});
  const ConfigNode merged = GuidedPlannerConfig("grid", overrides);
  const auto options = ReadOptions<GuidedPlannerOptions>(merged);
  const GuidanceOptions guidance =
      ReadOptions<GuidanceOptions>(ConfigNode(options.guidance, merged.source(), "guidance"));
  EXPECT_DOUBLE_EQ(guidance.scale, 0.8);
  EXPECT_EQ(guidance.window, (std::vector<int>{6, 9}));
  EXPECT_EQ(guidance.strategy, "weighted_sum");  // the file's other keys survive the merge
  EXPECT_EQ(guidance.injection, "x0_straight_through");
  ASSERT_TRUE(guidance.terms.IsSequence());
  EXPECT_EQ(guidance.terms[0]["name"].as<std::string>(), "grid");
  EXPECT_EQ(guidance.terms[0]["options"]["k"].as<int>(), 10);  // grid.yaml's top-10
  EXPECT_EQ(options.context.occupancy_options["unet"]["checkpoint"].as<std::string>(),
            guided_testing::SharedCheckpoints().unet);
}

TEST_F(GuidedPlannerFactoryTest, OverridesChangeThePlanAsTheyShould) {
  const PlannerInput input = SharedInput();
  const auto snapshot = [&](const std::vector<std::string>& extra) {
    ConfigNode overrides = CheckpointOverrides("grid");
    overrides.ApplyOverrides(extra);
    auto planner = MakeGuidedPlanner("grid", GuidedPlannerConfig("grid", overrides));
    planner->Reset(SharedScenario());
    return planner->Snapshot(input);
  };
  const GuidanceSnapshot guided = snapshot({"guidance.scale=1.0"});
  ASSERT_NE(guided.cost_volume, nullptr);
  EXPECT_TRUE(std::isfinite(guided.guided_energy));
  EXPECT_GT(guided.unguided_gradient.norm(), 0.0);
  EXPECT_FALSE(SamePoses(guided.guided, guided.unguided));
  const GuidanceSnapshot off = snapshot({"guidance.scale=0"});
  EXPECT_TRUE(SamePoses(off.guided, off.unguided));
  EXPECT_TRUE(SamePoses(off.unguided, guided.unguided));  // same seed, same call
  const GuidanceSnapshot outside = snapshot({"guidance.window=[20,21]"});
  EXPECT_TRUE(SamePoses(outside.guided, outside.unguided));
}

TEST_F(GuidedPlannerFactoryTest, OccupancyOptionsArePerPredictor) {
  // The grid file keeps the U-Net's options under `unet`, so another predictor can be chosen on
  // the command line; that predictor reads only its own entry.
  const PlannerInput input = SharedInput();
  for (const char* predictor : {"oracle", "constant_velocity"}) {
    ConfigNode overrides = CheckpointOverrides("grid");
    overrides.ApplyOverride(std::string("occupancy=") + predictor);
    auto planner = MakeGuidedPlanner("grid", GuidedPlannerConfig("grid", overrides));
    planner->Reset(SharedScenario());
    EXPECT_NE(planner->Snapshot(input).cost_volume, nullptr) << predictor;
  }
  ConfigNode own = CheckpointOverrides("grid");
  own.ApplyOverrides(
      {"occupancy=constant_velocity", "occupancy_options.constant_velocity.sigma0=x"});
  EXPECT_NE(ErrorOf("grid", own).find("sigma0"), std::string::npos) << ErrorOf("grid", own);
  ConfigNode mixed = CheckpointOverrides("grid");
  mixed.ApplyOverride("occupancy_options.checkpoint=elsewhere");
  const std::string error = ErrorOf("grid", mixed);
  EXPECT_NE(error.find("occupancy_options.checkpoint"), std::string::npos) << error;
  EXPECT_NE(error.find("mixes predictor options"), std::string::npos) << error;
}

TEST_F(GuidedPlannerFactoryTest, UnknownKeysAreErrorsNamingThem) {
  ConfigNode top = CheckpointOverrides("grid");
  top.ApplyOverride("occupancy_optoins.threads=1");
  const std::string error = ErrorOf("grid", top);
  EXPECT_NE(error.find("occupancy_optoins"), std::string::npos) << error;
  EXPECT_NE(error.find("did you mean 'occupancy_options'"), std::string::npos) << error;
  ConfigNode nested = CheckpointOverrides("grid");
  nested.ApplyOverride("guidance.scael=0.8");
  const std::string nested_error = ErrorOf("grid", nested);
  EXPECT_NE(nested_error.find("scael"), std::string::npos) << nested_error;
  EXPECT_NE(nested_error.find("did you mean 'scale'"), std::string::npos) << nested_error;
  EXPECT_NE(ErrorOf("gird", ConfigNode()).find("did you mean 'grid'"), std::string::npos);
}

TEST_F(GuidedPlannerFactoryTest, UnknownTermNameIsANearMissError) {
  ConfigNode overrides = CheckpointOverrides("grid");
  overrides.yaml()["guidance"]["terms"] = YAML::Load("[{name: gird, weight: 1.0}]");
  const std::string error = ErrorOf("grid", overrides);
  EXPECT_NE(error.find("gird"), std::string::npos) << error;
  EXPECT_NE(error.find("did you mean 'grid'"), std::string::npos) << error;
  ConfigNode strategy = CheckpointOverrides("unguided");
  strategy.ApplyOverride("guidance.strategy=weighted_sun");
  EXPECT_NE(ErrorOf("unguided", strategy).find("did you mean 'weighted_sum'"), std::string::npos);
}

}  // namespace
}  // namespace g2dp
