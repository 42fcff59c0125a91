// CommonRoad importer on the BSD fixtures (2018b, 2020a) and gzipped NGSIM files from
// ../shared/data (read in place), plus bad-input errors naming file, line and element.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "scenarios/commonroad_importer.h"
#include "scenarios/scenario_io.h"
#include "scenarios/validation.h"
#include "tests/scenarios/test_scenes_util.h"

namespace g2dp {
namespace {

namespace fs = std::filesystem;

const std::string kFixtures =
    std::string(G2DP_SHARED_DATA_DIR) + "/commonroad-io-fixtures/tests/test_scenarios/";
const std::string kNgsim =
    std::string(G2DP_SHARED_DATA_DIR) + "/commonroad-ngsim/scenarios/exercise/";

Scenario ImportOne(const std::string& path) {
  const std::vector<Scenario> scenes = ImportCommonRoadFile(path);
  EXPECT_EQ(scenes.size(), 1u) << path;
  return scenes.at(0);
}

// Fraction of the vehicles present at the start whose centre is on the drivable area.
double FractionOnRoad(const Scenario& s) {
  int on = 0, total = 0;
  for (const Agent& a : s.agents) {
    if (!a.ValidAt(s.start_frame()) || a.type != AgentType::kVehicle) continue;
    ++total;
    on += s.map.InDrivableArea(a.states[s.start_frame()].position());
  }
  return total == 0 ? 0.0 : static_cast<double>(on) / total;
}

TEST(CommonRoadImportTest, Format2018bKnownAnswers) {
  const Scenario s = ImportOne(kFixtures + "USA_US101-3_3_T-1.xml");
  EXPECT_EQ(s.id, "USA_US101-3_3_T-1");
  EXPECT_EQ(s.type, "commonroad_USA_US101");
  EXPECT_TRUE(s.HasTag("interstate"));
  EXPECT_EQ(s.map.lanes.size(), 12u);
  EXPECT_EQ(s.agents.size(), 12u);
  EXPECT_EQ(s.map.drivable_area.size(), 12u);
  const Lane* l31 = s.map.FindLane(31);
  ASSERT_NE(l31, nullptr);
  EXPECT_EQ(l31->successors, std::vector<int>{29});
  EXPECT_EQ(l31->right_neighbor, 33);
  EXPECT_EQ(l31->speed_limit, 0.0);  // this file gives none: unknown
  const Scenario lanker = ImportOne(kFixtures + "USA_Lanker-1_1_T-1.xml");
  ASSERT_NE(lanker.map.FindLane(3419), nullptr);
  EXPECT_DOUBLE_EQ(lanker.map.FindLane(3419)->speed_limit, 13.4112);  // <speedLimit>, m/s
  // Obstacle 363 at step 0 (the start frame): speed 10.6621 along -0.7727 rad.
  const Agent* car = s.FindAgent(363);
  ASSERT_NE(car, nullptr);
  const AgentState& st = car->states[s.start_frame()];
  EXPECT_TRUE(st.valid);
  EXPECT_DOUBLE_EQ(st.x, 20.3796);
  EXPECT_NEAR(st.vx, 10.6621 * std::cos(-0.7727), 1e-9);
  EXPECT_FALSE(car->ValidAt(s.start_frame() - 1));  // nothing observed before step 0
  EXPECT_NEAR(car->length, 4.1148, 1e-12);
  // Ego: box centre (0, 0) heading -0.72 moved back to the rear axle.
  const double back = s.ego_vehicle.rear_axle_to_center();
  EXPECT_NEAR(s.ego_initial.pose.x, -back * std::cos(-0.72), 1e-9);
  EXPECT_NEAR(s.ego_initial.pose.heading, -0.72, 1e-12);
  EXPECT_NEAR(s.ego_initial.speed(), 9.65, 1e-9);
  EXPECT_FALSE(s.has_expert_log());
  // Goal lanelet 31: the route ends there and is connected.
  ASSERT_FALSE(s.route.lane_ids.empty());
  EXPECT_EQ(s.route.lane_ids.back(), 31);
  EXPECT_TRUE(s.route.goal_region.has_value());
  // Goal time steps 30..31 (s after the start step 0) and speed 0..8.6007 m/s as tags.
  EXPECT_TRUE(s.HasTag("goal_time_s=3..3.1"));
  EXPECT_TRUE(s.HasTag("goal_speed_mps=0..8.6007"));
  EXPECT_EQ(ValidateScenario(s).size(), 0u) << ValidateScenario(s)[0];
}

// unknown_speed_limit_kmh fills only the lanelets the file gives none, and says so per file.
TEST(CommonRoadImportTest, UnknownSpeedLimitsFilledOnlyWhereTheFileHasNone) {
  CommonRoadImportOptions options;
  options.unknown_speed_limit_kmh = 104.6;  // US-101's 65 mph
  ImportReport report;
  const std::vector<Scenario> us101 =
      ImportCommonRoadFile(kFixtures + "USA_US101-3_3_T-1.xml", options, &report);
  ASSERT_EQ(us101.size(), 1u);
  for (const Lane& lane : us101[0].map.lanes) EXPECT_DOUBLE_EQ(lane.speed_limit, 104.6 / 3.6);
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_NE(report.warnings[0].find("USA_US101-3_3_T-1.xml: 12 of 12 lanelets have no speed limit"),
            std::string::npos)
      << report.warnings[0];
  ImportReport lanker_report;
  const Scenario lanker =
      ImportCommonRoadFile(kFixtures + "USA_Lanker-1_1_T-1.xml", options, &lanker_report).at(0);
  EXPECT_DOUBLE_EQ(lanker.map.FindLane(3419)->speed_limit, 13.4112);  // the file's own, kept
  options.unknown_speed_limit_kmh = -5.0;
  try {
    ImportCommonRoadFile(kFixtures + "USA_US101-3_3_T-1.xml", options);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown_speed_limit_kmh"), std::string::npos);
  }
}

TEST(CommonRoadImportTest, Format2020aLightsSignsIntersections) {
  const Scenario s = ImportOne(kFixtures + "USA_Peach-4_8_T-1.xml");
  EXPECT_EQ(s.map.intersections.size(), 1u);
  EXPECT_EQ(s.map.traffic_lights.size(), 4u);
  int connectors = 0;
  for (const Lane& lane : s.map.lanes) connectors += lane.is_connector;
  EXPECT_GT(connectors, 8);
  // A lanelet referencing sign 43839 (R2-1, 15.6464 m/s).
  int signed_lanes = 0;
  for (const Lane& lane : s.map.lanes) signed_lanes += std::abs(lane.speed_limit - 15.6464) < 1e-9;
  EXPECT_GT(signed_lanes, 0);
  for (const TrafficLight& light : s.map.traffic_lights) {
    ASSERT_EQ(static_cast<int>(light.states.size()), s.num_frames);
    for (TrafficLightState st : light.states) EXPECT_NE(st, TrafficLightState::kUnknown);
  }
  const Scenario gz = ImportOne(kFixtures + "USA_US101-4_1_T-1.xml");
  EXPECT_TRUE(gz.HasTag("highway"));  // 2020a <scenarioTags>
  ASSERT_NE(gz.FindAgent(373), nullptr);
  EXPECT_DOUBLE_EQ(gz.FindAgent(373)->states[gz.start_frame()].y, -38.8751);
  EXPECT_TRUE(gz.route.goal_region.has_value());  // rectangle goal
}

TEST(CommonRoadImportTest, CarsLineUpWithLanesAndScenesRoundTrip) {
  for (const std::string name : {"USA_US101-3_3_T-1.xml", "USA_US101-4_1_T-1.xml",
                                 "USA_Lanker-1_1_T-1.xml", "USA_Peach-4_8_T-1.xml"}) {
    const Scenario s = ImportOne(kFixtures + name);
    EXPECT_GE(FractionOnRoad(s), 0.9) << name;
    EXPECT_TRUE(s.map.InDrivableArea(s.ego_vehicle.BoxAt(s.ego_initial.pose).center)) << name;
    EXPECT_LE(s.duration(), 15.0 + 1e-9);
    const std::string path =
        (fs::temp_directory_path() / ("g2dp_cr_" + std::to_string(getpid()) + ".json.gz")).string();
    WriteScenario(s, path);
    testing_util::ExpectScenariosEqual(s, ReadScenario(path));
    fs::remove(path);
  }
}

class CommonRoadBadInputTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("g2dp_cr_bad_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    std::ifstream in(kFixtures + "USA_US101-3_3_T-1.xml");
    text_.assign(std::istreambuf_iterator<char>(in), {});
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  std::string Replaced(const std::string& from, const std::string& to) const {
    std::string t = text_;
    const size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  }
  std::string ErrorOf(const std::string& path) {
    try {
      ImportCommonRoadFile(path);
    } catch (const ScenarioFormatError& e) {
      return e.what();
    }
    return "no error";
  }
  fs::path dir_;
  std::string text_;
};

TEST_F(CommonRoadBadInputTest, ErrorsNameFileLineAndElement) {
  EXPECT_NE(ErrorOf(Write("cut.xml", text_.substr(0, text_.size() / 2))).find("cut.xml:"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Write("cut.xml", text_.substr(0, text_.size() / 2))).find("malformed XML"),
            std::string::npos);
  const std::string unknown = ErrorOf(Write(
      "unknown.xml", Replaced("<lanelet id=\"31\">", "<road id=\"5\"/>\n  <lanelet id=\"31\">")));
  EXPECT_NE(unknown.find("unknown.xml:2: <road id=\"5\"> is an unknown element"), std::string::npos)
      << unknown;
  const std::string version = ErrorOf(Write("v.xml", Replaced("2018b", "2017a")));
  EXPECT_NE(version.find("unsupported commonRoadVersion '2017a'"), std::string::npos) << version;
  const std::string rate =
      ErrorOf(Write("rate.xml", Replaced("timeStepSize=\"0.1\"", "timeStepSize=\"0.2\"")));
  EXPECT_NE(rate.find("only 0.1 s"), std::string::npos) << rate;
  const std::string number = ErrorOf(Write("num.xml", Replaced("<x>-44.8542</x>", "<x>abc</x>")));
  EXPECT_NE(number.find("num.xml:5: <x> is not a finite number: 'abc'"), std::string::npos)
      << number;
  std::string no_shape = Replaced("<shape>", "<form>");
  no_shape.replace(no_shape.find("</shape>"), 8, "</form>");
  const std::string shape = ErrorOf(Write("shape.xml", no_shape));
  EXPECT_NE(shape.find("<obstacle id=\"363\"> has no <shape>"), std::string::npos) << shape;
}

// Obstacle 363 of the fixture as another type: mapped (trains, motorcycles as vehicles), or, when
// unknown, kept as a vehicle with a warning naming file, line and type.
TEST_F(CommonRoadBadInputTest, ObstacleTypesMappedAndUnknownKeptWithAWarning) {
  const std::vector<std::pair<std::string, AgentType>> cases = {
      {"bicycle", AgentType::kBicycle},    {"pedestrian", AgentType::kPedestrian},
      {"motorcycle", AgentType::kVehicle}, {"train", AgentType::kVehicle},
      {"bus", AgentType::kVehicle},        {"spaceship", AgentType::kVehicle}};
  for (const auto& [name, type] : cases) {
    ImportReport report;
    const std::string text = Replaced("<type>car</type>", "<type>" + name + "</type>");
    const std::vector<Scenario> scenes =
        ImportCommonRoadFile(Write(name + ".xml", text), {}, &report);
    ASSERT_EQ(scenes.size(), 1u) << name;
    const auto it = std::find_if(scenes[0].agents.begin(), scenes[0].agents.end(),
                                 [](const Agent& a) { return a.id == 363; });
    ASSERT_NE(it, scenes[0].agents.end()) << name;
    EXPECT_EQ(it->type, type) << name;
    EXPECT_EQ(report.warnings.size(), name == "spaceship" ? 1u : 0u) << name;
  }
  ImportReport report;
  ImportCommonRoadFile(Write("type.xml", Replaced("<type>car</type>", "<type>spaceship</type>")),
                       {}, &report);
  ASSERT_EQ(report.warnings.size(), 1u);
  // The fixture's obstacle 363 starts on line 3920.
  EXPECT_NE(report.warnings[0].find("type.xml:3920: <obstacle id=\"363\"> unknown obstacle type "
                                    "'spaceship', kept as a vehicle"),
            std::string::npos)
      << report.warnings[0];
}

TEST_F(CommonRoadBadInputTest, DatasetSkipsBadFilesAndReadsGzip) {
  fs::copy_file(kNgsim + "USA_Lanker-1_10_T-1.xml.gz", dir_ / "a.xml.gz");
  fs::copy_file(kNgsim + "USA_Lanker-1_11_T-1.xml.gz", dir_ / "b.xml.gz");
  Write("c.xml", text_.substr(0, 5000));
  ImportReport report;
  const std::vector<Scenario> scenes = ImportCommonRoadDataset(dir_.string(), {}, &report);
  EXPECT_EQ(report.files_read, 3);
  ASSERT_EQ(report.file_errors.size(), 1u);
  EXPECT_NE(report.file_errors[0].find("c.xml"), std::string::npos);
  EXPECT_EQ(static_cast<int>(scenes.size()) + report.scenarios_filtered, 2);
  EXPECT_EQ(report.scenarios_kept, static_cast<int>(scenes.size()));
  for (const Scenario& s : scenes) EXPECT_GE(FractionOnRoad(s), 0.8) << s.id;
}

TEST_F(CommonRoadBadInputTest, InvalidInitialStatesAreFilteredAndCounted) {
  // Car 363 moved onto the ego's start (0, 0): the ego box overlaps it.
  Write("overlap.xml",
        Replaced("<x>20.3796</x>\n          <y>-18.5216</y>", "<x>0.5</x>\n          <y>-0.4</y>"));
  std::ofstream(dir_ / "good.xml") << text_;
  ImportReport report;
  const std::vector<Scenario> scenes = ImportCommonRoadDataset(dir_.string(), {}, &report);
  ASSERT_EQ(scenes.size(), 1u);
  EXPECT_EQ(report.scenarios_made(), 2);
  EXPECT_EQ(report.scenarios_kept, 1);
  EXPECT_EQ(report.scenarios_filtered, 1);
  EXPECT_EQ(report.filtered_by_reason.at("ego overlaps an agent"), 1);
  ASSERT_EQ(report.filtered.size(), 1u);
  EXPECT_NE(report.filtered[0].find("USA_US101-3_3_T-1"), std::string::npos);
  EXPECT_NE(report.Summary().find("1 filtered (invalid initial state: ego overlaps an agent 1)"),
            std::string::npos)
      << report.Summary();
  EXPECT_NE(report.Summary().find("2 windows made"), std::string::npos) << report.Summary();
  // Goal intervals must be ordered.
  const std::string interval = ErrorOf(Write(
      "interval.xml", Replaced("<intervalStart>30</intervalStart>\n        <intervalEnd>31",
                               "<intervalStart>31</intervalStart>\n        <intervalEnd>30")));
  EXPECT_NE(interval.find("<time> has intervalEnd < intervalStart"), std::string::npos) << interval;
}

}  // namespace
}  // namespace g2dp
