// `g2dp scenarios show / validate / render`: the library functions and the CLI wiring.
#include "experiments/cli/cmd_scenarios.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "experiments/cli/commands.h"
#include "scenarios/scenario_io.h"

namespace g2dp {
namespace {

namespace fs = std::filesystem;

// A 2-lane straight road along +x, the ego on lane 1 at 8 m/s, one car ahead, one pedestrian.
Scenario SmallScenario(const std::string& id) {
  Scenario s;
  s.id = id;
  s.type = "following_lane_with_lead";
  s.history_frames = 5;
  s.num_frames = 26;
  for (int i = 0; i < 2; ++i) {
    Lane lane;
    lane.id = i + 1;
    const double y = -1.75 - 3.5 * i;
    lane.centerline = Polyline({{0, y}, {100, y}});
    lane.left_boundary = {{0, y + 1.75}, {100, y + 1.75}};
    lane.right_boundary = {{0, y - 1.75}, {100, y - 1.75}};
    lane.speed_limit = 15.0;
    s.map.lanes.push_back(lane);
  }
  s.map.lanes[0].right_neighbor = 2;
  s.map.lanes[1].left_neighbor = 1;
  s.map.drivable_area = {{{0, -7}, {100, -7}, {100, 0}, {0, 0}}};
  s.map.walkways = {{1, {{0, -10}, {100, -10}, {100, -7}, {0, -7}}}};
  s.map.BuildIndex();
  Agent car;
  car.id = 7;
  Agent walker;
  walker.id = 8;
  walker.type = AgentType::kPedestrian;
  walker.length = walker.width = 0.6;
  for (int k = 0; k < s.num_frames; ++k) {
    const double t = s.TimeOf(k);
    car.states.push_back({30 + 6 * t, -1.75, 0, 6, 0, true});
    walker.states.push_back({40 + t, -8.5, 0, 1, 0, true});
    EgoState e;
    e.time = t;
    e.pose = Pose2{10 + 8 * t, -1.75, 0};
    e.vx = 8;
    s.expert_log.push_back(e);
  }
  s.agents = {car, walker};
  s.ego_initial = s.expert_log[s.start_frame()];
  s.route.lane_ids = {1};
  s.route.goal = Pose2{90, -1.75, 0};
  return s;
}

class CmdScenariosTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("g2dp_cmd_scenarios_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "suite");
    WriteScenario(SmallScenario("good_a"), Path("suite/a.json"));
    WriteScenario(SmallScenario("good_b"), Path("suite/b.json.gz"));
    Scenario overlap = SmallScenario("overlapping");
    overlap.agents[0].states[overlap.start_frame()].x = 12.0;
    WriteScenario(overlap, Path("suite/c.json"));
    std::ofstream(Path("suite/d.json")) << "{\"format_version\": 1, \"id\": ";
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

TEST_F(CmdScenariosTest, ShowSummarisesAScenario) {
  std::ostringstream out;
  ShowScenarioFile(Path("suite/b.json.gz"), out);
  const std::string text = out.str();
  EXPECT_NE(text.find("id:          good_b"), std::string::npos) << text;
  EXPECT_NE(text.find("following_lane_with_lead"), std::string::npos);
  EXPECT_NE(text.find("2 lanes (0 connectors)"), std::string::npos);
  EXPECT_NE(text.find("pedestrian 1, vehicle 1"), std::string::npos);
  EXPECT_NE(text.find("duration 2.0 s"), std::string::npos);
  EXPECT_NE(text.find("speed min/mean/max 8.00 / 8.00 / 8.00 m/s"), std::string::npos) << text;
  EXPECT_THROW(ShowScenarioFile(Path("suite/d.json"), out), ScenarioFormatError);
}

TEST_F(CmdScenariosTest, ValidateReportsEveryBadFileAndGoesOn) {
  std::ostringstream out;
  EXPECT_EQ(ValidateScenarioFiles(Path("suite"), out), 2);
  const std::string text = out.str();
  EXPECT_NE(text.find("ok    " + Path("suite/a.json")), std::string::npos) << text;
  EXPECT_NE(text.find("ok    " + Path("suite/b.json.gz")), std::string::npos) << text;
  EXPECT_NE(text.find("ego overlaps vehicle 7"), std::string::npos) << text;
  EXPECT_NE(text.find("d.json: malformed JSON"), std::string::npos) << text;
  EXPECT_NE(text.find("2 of 4 files valid"), std::string::npos) << text;
  std::ostringstream one;
  EXPECT_EQ(ValidateScenarioFiles(Path("suite/a.json"), one), 0);
}

TEST_F(CmdScenariosTest, RenderWritesOnePngPerReadableScenario) {
  std::ostringstream out;
  EXPECT_EQ(RenderScenarioFiles(Path("suite"), Path("png"), 10, out), 1);
  for (const std::string id : {"good_a", "good_b", "overlapping"}) {
    const cv::Mat image = cv::imread(Path("png/" + id + ".png"));
    ASSERT_FALSE(image.empty()) << id;
    EXPECT_GE(image.cols, 300);
    EXPECT_EQ(image.cols, image.rows);
  }
  EXPECT_NE(out.str().find("3 of 4 scenarios rendered"), std::string::npos) << out.str();
}

TEST_F(CmdScenariosTest, CommandLineExitCodesAndHelp) {
  auto parse = [](std::vector<std::string> args) {
    CLI::App app{"g2dp"};
    AddScenariosCommands(app);
    std::reverse(args.begin(), args.end());
    app.parse(args);
  };
  EXPECT_NO_THROW(parse({"scenarios", "validate", Path("suite/a.json")}));
  try {
    parse({"scenarios", "validate", Path("suite")});
    ADD_FAILURE() << "validate of a bad suite succeeded";
  } catch (const CLI::RuntimeError& e) {
    EXPECT_EQ(e.get_exit_code(), 1);
  }
  EXPECT_NO_THROW(parse({"scenarios", "render", Path("suite/a.json"), "--out", Path("cli")}));
  EXPECT_TRUE(fs::exists(Path("cli/good_a.png")));
  for (const std::string sub : {"show", "validate", "render", "import"}) {
    EXPECT_THROW(parse({"scenarios", sub, "--help"}), CLI::CallForHelp) << sub;
  }
  EXPECT_THROW(parse({"scenarios", "render", Path("suite/a.json")}), CLI::RequiredError);
}

TEST_F(CmdScenariosTest, ImportWritesASuiteOfRecordedScenes) {
  std::ostringstream out;
  const std::string fixtures =
      std::string(G2DP_SHARED_DATA_DIR) + "/commonroad-io-fixtures/tests/test_scenarios";
  EXPECT_EQ(ImportScenarioFiles("commonroad", fixtures, Path("imported"), out), 4);
  EXPECT_NE(out.str().find("4 files read, 4 scenarios kept"), std::string::npos) << out.str();
  const std::vector<std::string> files = ListSuiteFiles(Path("imported"));
  ASSERT_EQ(files.size(), 4u);
  EXPECT_EQ(ReadScenario(files[0]).id, "USA_Lanker-1_1_T-1");
  std::ostringstream report;
  EXPECT_EQ(ValidateScenarioFiles(Path("imported"), report), 0) << report.str();
  EXPECT_THROW(ImportScenarioFiles("lidar", fixtures, Path("x"), out), std::invalid_argument);
  // --unknown-speed-limit-kmh reaches the importer: US-101's lanelets get the limit, with a
  // warning naming the file.
  std::ostringstream filled_out;
  ImportFlags flags;
  flags.unknown_speed_limit_kmh = 104.6;
  EXPECT_EQ(ImportScenarioFiles("commonroad", fixtures, Path("filled"), filled_out, flags), 4);
  EXPECT_NE(filled_out.str().find("warning: " + fixtures + "/USA_US101-3_3_T-1.xml: 12 of 12"),
            std::string::npos)
      << filled_out.str();
  for (const std::string& file : ListSuiteFiles(Path("filled"))) {
    for (const Lane& lane : ReadScenario(file).map.lanes) EXPECT_GT(lane.speed_limit, 0.0) << file;
  }
}

TEST(BuiltinCommandsTest, ScenariosGroupIsRegistered) {
  CLI::App app{"g2dp"};
  for (CommandAdder add : BuiltinCommands()) add(app);
  CLI::App* group = app.get_subcommand("scenarios");
  ASSERT_NE(group, nullptr);
  for (const std::string sub : {"show", "validate", "render", "import"}) {
    EXPECT_NE(group->get_subcommand(sub), nullptr) << sub;
  }
}

}  // namespace
}  // namespace g2dp
