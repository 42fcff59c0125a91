// `g2dp eval collisions`: the collisions of `simulate --save-logs` logs, classified as nuPlan's
// metric classifies them, and its errors for a missing folder and a log of another suite.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "experiments/cli/commands.h"
#include "scenarios/scenario_io.h"
#include "tests/experiments/guided_test_util.h"

namespace g2dp {
namespace {

namespace fs = std::filesystem;

class EvalCollisionsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("g2dp_eval_collisions_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "suite");
    // A stopped car 16 m ahead of the ego's start, in its lane; and the same road without it.
    Scenario hit = guided_testing::StraightRoadScenario("road_hit");
    hit.agents[0].type = AgentType::kVehicle;
    for (AgentState& state : hit.agents[0].states) state.x = 30.0;
    WriteScenario(hit, (dir_ / "suite" / "road_hit.json").string());
    WriteScenario(guided_testing::StraightRoadScenario("road_free"),
                  (dir_ / "suite" / "road_free.json").string());
  }
  void TearDown() override { fs::remove_all(dir_); }

  static void Parse(std::vector<std::string> args) {
    CLI::App app{"g2dp"};
    for (CommandAdder add : BuiltinCommands()) add(app);
    std::reverse(args.begin(), args.end());
    app.parse(args);
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

TEST_F(EvalCollisionsTest, ListsTheStoppedCarThatConstantVelocityHits) {
  Parse({"simulate", "--suite", Path("suite"), "--planner", "constant_velocity", "--mode", "nr",
         "--threads", "1", "--save-logs", "--out", Path("cv")});
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  Parse({"eval", "collisions", Path("cv/logs"), "--suite", Path("suite")});
  const std::string out = testing::internal::GetCapturedStdout();
  const std::string summary = testing::internal::GetCapturedStderr();
  // One collision, on road_hit: track 7, a vehicle, stopped, at fault, the ego at 8 m/s.
  EXPECT_NE(out.find("\nroad_hit,nr,"), std::string::npos) << out;
  EXPECT_NE(out.find(",7,vehicle,stopped_track,1,8.00,0.00,"), std::string::npos) << out;
  EXPECT_EQ(out.find("road_free"), std::string::npos) << out;
  EXPECT_NE(summary.find("2 logs, 1 with an at-fault collision"), std::string::npos) << summary;
  EXPECT_NE(summary.find("stopped_track,vehicle: 1"), std::string::npos) << summary;
}

TEST_F(EvalCollisionsTest, NamesAMissingFolderAndALogOfAnotherSuite) {
  try {
    Parse({"eval", "collisions", Path("none"), "--suite", Path("suite")});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find(Path("none")), std::string::npos) << error.what();
  }
  Parse({"simulate", "--suite", Path("suite"), "--planner", "idm", "--mode", "nr", "--threads", "1",
         "--save-logs", "--out", Path("idm")});
  fs::remove(dir_ / "suite" / "road_free.json");
  try {
    Parse({"eval", "collisions", Path("idm/logs"), "--suite", Path("suite")});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("'road_free'"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace g2dp
