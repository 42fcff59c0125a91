// TAF-BW layout on the hand-made fixture of tests/data/taf_signals/make_fixture.py: agent
// types (Bike, Pedestrian, Truck, INTERACTION's pedestrian/bicycle, an unknown Tram kept as a
// vehicle with a warning naming file, line and type), signal phases + MAP .kml -> per-frame light
// states of the lanes they control, and bad signal input naming file, line and field.
#include "scenarios/interaction_signals.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "scenarios/interaction_importer.h"
#include "scenarios/scenario_io.h"

namespace g2dp {
namespace {

namespace fs = std::filesystem;

const std::string kFixture = G2DP_TAF_FIXTURE;  // written by tests/data/taf_signals/make_fixture.py
const std::string kRecording = kFixture + "/recorded_trackfiles/rec/";

InteractionImportOptions FixtureOptions() {
  InteractionImportOptions options;
  options.history_frames = 10;
  options.min_ego_future_s = 2.0;
  return options;
}

Scenario ImportFixture(ImportReport* report) {
  const std::vector<Scenario> scenes = ImportInteractionDataset(kFixture, FixtureOptions(), report);
  EXPECT_EQ(scenes.size(), 1u);  // only the car drives an ego (the truck is parked)
  return scenes.at(0);
}

const Agent& AgentById(const Scenario& s, int id) {
  const auto it =
      std::find_if(s.agents.begin(), s.agents.end(), [id](const Agent& a) { return a.id == id; });
  EXPECT_NE(it, s.agents.end()) << id;
  return *it;
}

TEST(InteractionSignalsTest, AgentTypesMappedAndUnknownKeptAsAVehicle) {
  ImportReport report;
  const Scenario s = ImportFixture(&report);
  EXPECT_EQ(s.id, "rec_000_ego1_0");
  EXPECT_EQ(AgentById(s, 2).type, AgentType::kBicycle);     // Bike
  EXPECT_NEAR(AgentById(s, 2).length, 2.0, 1e-12);          // its recorded box
  EXPECT_EQ(AgentById(s, 3).type, AgentType::kPedestrian);  // Pedestrian
  EXPECT_EQ(AgentById(s, 4).type, AgentType::kVehicle);     // Tram: unknown, kept
  EXPECT_NEAR(AgentById(s, 4).length, 30.0, 1e-12);
  EXPECT_EQ(AgentById(s, 5).type, AgentType::kVehicle);     // Truck
  EXPECT_EQ(AgentById(s, 6).type, AgentType::kBicycle);     // pedestrian/bicycle at 5 m/s
  EXPECT_EQ(AgentById(s, 7).type, AgentType::kPedestrian);  // pedestrian/bicycle at 1.2 m/s
  ASSERT_EQ(report.warnings.size(), 2u);
  // The MAP connection is linked before the tracks are read. The Tram's first row is line 122;
  // one warning per file and type, however many rows.
  EXPECT_EQ(
      report.warnings[0],
      kRecording + "rec.kml: connection 40 -> 11: no road lane along its source lane; no light");
  EXPECT_EQ(
      report.warnings[1],
      kRecording + "vehicle_tracks_000.csv:122: unknown agent_type 'Tram', kept as a vehicle");
  EXPECT_NE(report.Summary().find(", 2 warnings"), std::string::npos) << report.Summary();
}

TEST(InteractionSignalsTest, UnknownTypeWarnsOnStderrWithoutAReport) {
  const Map map = ReadLanelet2Map(kFixture + "/maps/rec.osm",
                                  ReadRecordingMeta(kRecording + "meta_data.csv")[0].second);
  testing::internal::CaptureStderr();
  ImportInteractionTracks(kRecording + "vehicle_tracks_000.csv", map,
                          ReadRecordingMeta(kRecording + "meta_data.csv")[0].second, "rec",
                          FixtureOptions());
  EXPECT_EQ(testing::internal::GetCapturedStderr(),
            "warning: " + kRecording +
                "vehicle_tracks_000.csv:122: unknown agent_type 'Tram', kept as a vehicle\n");
}

TEST(InteractionSignalsTest, SignalPhasesBecomeLightStatesPerFrame) {
  ImportReport report;
  const Scenario s = ImportFixture(&report);
  ASSERT_EQ(s.num_frames, 40);
  // Group 1 controls 1 -> 11: ingress lane 1 and junction lane 2 (not the egress lane 3); group
  // 2 the lanes 4 and 5 of row 2. The pedestrian stub 30 -> 31 and the off-road 40 give none.
  // 50 -> 51 starts and ends in junction lane 2: that lane alone (lane 2 keeps light 1's state,
  // the first light that lists it).
  ASSERT_EQ(s.map.traffic_lights.size(), 3u);
  EXPECT_EQ(s.map.traffic_lights[0].lane_ids, (std::vector<int>{1, 2}));
  EXPECT_EQ(s.map.traffic_lights[1].lane_ids, (std::vector<int>{4, 5}));
  EXPECT_EQ(s.map.traffic_lights[2].lane_ids, (std::vector<int>{2}));
  EXPECT_NEAR(s.map.traffic_lights[0].stop_line_center.x(), 0.0, 1e-3);
  EXPECT_NEAR(s.map.traffic_lights[0].stop_line_center.y(), 1.5, 1e-3);
  EXPECT_NEAR(s.map.traffic_lights[0].stop_line_heading, 0.0, 1e-6);
  using L = TrafficLightState;
  for (int k = 0; k < s.num_frames; ++k) {
    // Group 1: stop-and-remain to 0.9 s, pre-movement (red) to 1.4 s, green rows to 2.5 s, held
    // 1 s, then unknown.
    const L one = k < 15 ? L::kRed : k <= 35 ? L::kGreen : L::kUnknown;
    // Group 2: green to 0.9 s, clearance (yellow) to 1.2 s, held 1 s to 2.2 s, then unknown.
    const L two = k < 10 ? L::kGreen : k <= 22 ? L::kYellow : L::kUnknown;
    EXPECT_EQ(s.map.LightState(1, k), one) << k;
    EXPECT_EQ(s.map.LightState(2, k), one) << k;
    EXPECT_EQ(s.map.LightState(4, k), two) << k;
    EXPECT_EQ(s.map.LightState(3, k), L::kUnknown) << k;
  }
}

// Agent 2 (the Bike, x = -40 + 0.5 k at 5 m/s) with its y jittering +-0.1 m frame by frame:
// recorded as is by default; with agent_smooth_frames the cubic Savitzky-Golay filter damps the
// jitter and keeps the linear motion.
TEST(InteractionSignalsTest, AgentSmoothingDampsJitterAndKeepsMotion) {
  std::ifstream in(kRecording + "vehicle_tracks_000.csv");
  std::string text(std::istreambuf_iterator<char>(in), {});
  int k = 0;
  for (size_t at = text.find(",Bike,"); at != std::string::npos; at = text.find(",Bike,", at + 1)) {
    const size_t y = text.find(",4.5,", at);
    text.replace(y, 5, k++ % 2 == 0 ? ",4.6," : ",4.4,");
  }
  const fs::path path =
      fs::temp_directory_path() / ("g2dp_smooth_" + std::to_string(getpid()) + "_000.csv");
  std::ofstream(path) << text;
  const RecordingInfo info = ReadRecordingMeta(kRecording + "meta_data.csv")[0].second;
  const Map map = ReadLanelet2Map(kFixture + "/maps/rec.osm", info);
  InteractionImportOptions options = FixtureOptions();
  ImportReport report;
  const Scenario raw = ImportInteractionTracks(path.string(), map, info, "j", options, &report)[0];
  options.agent_smooth_frames = 11;
  const Scenario smooth =
      ImportInteractionTracks(path.string(), map, info, "j", options, &report)[0];
  fs::remove(path);
  double raw_jitter = 0.0, smooth_jitter = 0.0;
  for (int f = 5; f < 35; ++f) {  // away from the run's ends
    const AgentState& a = AgentById(raw, 2).states[f];
    const AgentState& b = AgentById(smooth, 2).states[f];
    raw_jitter = std::max(raw_jitter, std::abs(a.y - 4.5));
    smooth_jitter = std::max(smooth_jitter, std::abs(b.y - 4.5));
    EXPECT_NEAR(b.x, -40.0 + 0.5 * f, 1e-9) << f;
    EXPECT_NEAR(b.vx, 5.0, 1e-9) << f;
  }
  EXPECT_NEAR(raw_jitter, 0.1, 1e-9);
  EXPECT_LT(smooth_jitter, 0.05);
  options.agent_smooth_frames = 4;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_EQ(error, "agent_smooth_frames must be 0 or odd and >= 5, not 4");
}

class SignalBadInputTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("g2dp_sig_bad_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string PhasesError(const std::string& csv) {
    const std::string path = (dir_ / "signal_phases_000.csv").string();
    std::ofstream(path) << csv;
    try {
      ReadSignalPhases(path, 10.0);
    } catch (const ScenarioFormatError& e) {
      return e.what();
    }
    return "no error";
  }
  std::string KmlError(const std::string& placemark) {
    const std::string path = (dir_ / "x.kml").string();
    std::ofstream(path) << "<kml>\n<Document>\n" << placemark << "</Document>\n</kml>\n";
    try {
      ReadSignalMap(path, RecordingInfo{});
    } catch (const ScenarioFormatError& e) {
      return e.what();
    }
    return "no error";
  }
  fs::path dir_;
};

TEST_F(SignalBadInputTest, PhaseErrorsNameFileLineAndColumn) {
  const std::string header = "signal_group_id,timestamp_ms,movement_state\n";
  EXPECT_EQ(PhasesError(header + "1,0,STOP_AND_REMAIN\n1,100,GREENISH\n"),
            (dir_ / "signal_phases_000.csv").string() +
                ":3: column 'movement_state': unknown state 'GREENISH'");
  EXPECT_NE(PhasesError(header + "1,150,DARK\n").find(":2: column 'timestamp_ms': 150 ms is not"),
            std::string::npos);
  EXPECT_NE(PhasesError(header + "1.5,0,DARK\n")
                .find(":2: column 'signal_group_id': not an "
                      "integer '1.5'"),
            std::string::npos);
  EXPECT_NE(PhasesError(header + "1e12,0,DARK\n")
                .find(":2: column 'signal_group_id': not an integer '1e12'"),
            std::string::npos);
  EXPECT_NE(PhasesError("signal_group_id,timestamp_ms\n1,0\n")
                .find(":1: has no column "
                      "'movement_state'"),
            std::string::npos);
  EXPECT_EQ(
      PhasesError(header + "1,0,protected-Movement-Allowed\n1,0,caution_conflicting_traffic\n"),
      "no error");
}

TEST_F(SignalBadInputTest, MapErrorsNameFileLineAndLane) {
  const std::string lane =
      "<Placemark>\n<name>Lane 1</name>\n<LineString><coordinates>0,0,0 0.001,0,0"
      "</coordinates></LineString>\n<ExtendedData>\n<Data "
      "name=\"Source\"><value>1</value></Data>\n";
  const std::string path = (dir_ / "x.kml").string();
  EXPECT_EQ(KmlError(lane + "<Data name=\"Sink\"><value>2, 3</value></Data>\n"
                            "<Data name=\"SignalGroup\"><value>1</value></Data>\n"
                            "</ExtendedData>\n</Placemark>\n"),
            path + ":3: <Placemark> 'Lane 1' has 2 Sink ids but 1 SignalGroup ids");
  EXPECT_EQ(KmlError(lane + "<Data name=\"Sink\"><value>2</value></Data>\n"
                            "<Data name=\"SignalGroup\"><value>one</value></Data>\n"
                            "</ExtendedData>\n</Placemark>\n"),
            path + ":3: <Placemark> 'Lane 1' SignalGroup: not an integer 'one'");
  EXPECT_EQ(KmlError(lane + "<Data name=\"Sink\"><value>2</value></Data>\n"
                            "<Data name=\"SignalGroup\"><value>1</value></Data>\n"
                            "</ExtendedData>\n</Placemark>\n"),
            path + ": lane 1 leads into lane 2, which the file does not have");
  std::string bad = lane;
  bad.replace(bad.find("0.001,0,0"), 9, "0.001;0");
  EXPECT_NE(KmlError(bad + "</ExtendedData>\n</Placemark>\n")
                .find(":3: <Placemark> 'Lane 1' has a bad coordinate '0.001;0'"),
            std::string::npos);
}

}  // namespace
}  // namespace g2dp
