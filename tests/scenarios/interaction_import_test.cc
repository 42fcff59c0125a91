// INTERACTION-format importer: projection, Lanelet2 map, CSV tracks by header, TAF-BW scenes
// (read in place from ../shared/data), and bad-input errors naming file and line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "scenarios/interaction_importer.h"
#include "scenarios/scenario_io.h"
#include "scenarios/validation.h"

namespace g2dp {
namespace {

namespace fs = std::filesystem;

const std::string kFixture = std::string(G2DP_SHARED_DATA_DIR) + "/interaction-fixture/";
const std::string kTafBw = std::string(G2DP_SHARED_DATA_DIR) + "/taf-bw";

TEST(InteractionImportTest, ScaledSphericalMercator) {
  const Vec2 origin = ProjectLatLon(49.0, 8.4, 49.0, 8.4);
  EXPECT_NEAR(origin.norm(), 0.0, 1e-9);
  const double s = std::cos(49.0 * kPi / 180.0);
  const Vec2 east = ProjectLatLon(49.0, 8.401, 49.0, 8.4);
  EXPECT_NEAR(east.x(), s * 6378137.0 * 0.001 * kPi / 180.0, 1e-6);
  EXPECT_NEAR(east.y(), 0.0, 1e-9);
  // North: scaled Mercator y ~ R dphi for small steps (within 0.1 %).
  const Vec2 north = ProjectLatLon(49.001, 8.4, 49.0, 8.4);
  EXPECT_NEAR(north.y(), 6378137.0 * 0.001 * kPi / 180.0, 0.2);
  EXPECT_NEAR(ProjectLatLon(0.0, 0.0009064, 0.0, 0.0).x(), 100.9, 0.1);
}

TEST(InteractionImportTest, FixtureMapAndTracks) {
  const Map map = ReadLanelet2Map(kFixture + "maps/.TestScenarioForScripts.osm", RecordingInfo{});
  ASSERT_EQ(map.lanes.size(), 2u);
  // Lanelet 20 (left way 11 at y ~ 4, right way 10 at y ~ 1) runs +x; lanelet 21 shares way 11
  // as its left bound, so it runs -x and is no neighbour.
  EXPECT_NEAR(map.lanes[0].centerline.HeadingAt(1.0), 0.0, 1e-3);
  EXPECT_NEAR(std::abs(map.lanes[1].centerline.HeadingAt(1.0)), kPi, 1e-3);
  EXPECT_NEAR(map.lanes[0].centerline.points()[0].y(), 2.51, 0.02);
  EXPECT_NEAR(map.lanes[0].width, 3.0, 0.02);
  EXPECT_EQ(map.lanes[0].left_neighbor, -1);
  EXPECT_EQ(map.lanes[1].left_neighbor, -1);

  InteractionImportOptions options;
  options.history_frames = 10;
  options.min_ego_future_s = 3.0;
  const std::vector<Scenario> scenes = ImportInteractionTracks(
      kFixture + "recorded_trackfiles/.TestScenarioForScripts/vehicle_tracks_000.csv", map,
      RecordingInfo{}, "fixture", options);
  ASSERT_FALSE(scenes.empty());
  const Scenario& s = scenes[0];
  EXPECT_EQ(s.id, "fixture_000_ego1_0");
  EXPECT_EQ(s.history_frames, 10);
  ASSERT_EQ(static_cast<int>(s.expert_log.size()), s.num_frames);
  // Track 1: x = frame, y = 2.5, 10 m/s; the start frame is its 11th state (x = 11).
  const double back = s.ego_vehicle.rear_axle_to_center();
  EXPECT_NEAR(s.ego_initial.pose.x, 11.0 - back, 1e-9);
  EXPECT_NEAR(s.ego_initial.pose.y, 2.5, 1e-9);
  EXPECT_NEAR(s.ego_initial.vx, 10.0, 1e-9);
  EXPECT_NEAR(s.ego_vehicle.length(), 4.0, 1e-9);  // the recorded box
  EXPECT_NEAR(s.ego_vehicle.width, 1.8, 1e-9);
  EXPECT_EQ(s.route.lane_ids, std::vector<int>{1});
  EXPECT_EQ(ValidateScenario(s), std::vector<std::string>{});
}

// The scenes of a track file with `text` on `map` (1 s history, egos with >= 3 s after it).
std::vector<Scenario> ImportTracksText(const std::string& text, const Map& map,
                                       const std::string& prefix) {
  const fs::path path =
      fs::temp_directory_path() /
      ("g2dp_ia_" + prefix + "_" + std::to_string(getpid()) + "_vehicle_tracks_000.csv");
  std::ofstream(path) << text;
  InteractionImportOptions options;
  options.history_frames = 10;
  options.min_ego_future_s = 3.0;
  const std::vector<Scenario> scenes =
      ImportInteractionTracks(path.string(), map, RecordingInfo{}, prefix, options);
  fs::remove(path);
  return scenes;
}

TEST(InteractionImportTest, VelocityAndHeadingAgainstTheMotionAreRepaired) {
  // Track 1 of the fixture drives +x at 10 m/s; record its velocity and heading backwards, as
  // k733_2018-05-02 records its velocities.
  const Map map = ReadLanelet2Map(kFixture + "maps/.TestScenarioForScripts.osm", RecordingInfo{});
  std::ifstream in(kFixture + "recorded_trackfiles/.TestScenarioForScripts/vehicle_tracks_000.csv");
  std::string text(std::istreambuf_iterator<char>(in), {});
  for (size_t at = text.find(",2.5,10,0,0,"); at != std::string::npos;
       at = text.find(",2.5,10,0,0,", at)) {
    text.replace(at, 12, ",2.5,-10,0,3.1,");
  }
  const std::vector<Scenario> scenes = ImportTracksText(text, map, "flip");
  ASSERT_FALSE(scenes.empty());
  EXPECT_EQ(scenes[0].id, "flip_000_ego1_0");
  // Velocity = position differences (10 m/s along +x), heading turned by pi: 3.1 - pi.
  EXPECT_NEAR(scenes[0].ego_initial.vx, 10.0 * std::cos(3.1 - kPi), 1e-6);
  EXPECT_NEAR(WrapAngle(scenes[0].ego_initial.pose.heading), 3.1 - kPi, 1e-9);
}

// One car on the fixture's map accelerating at 1 m/s^2 from 5 m/s (x = 1 + 5 t + t^2 / 2), its
// positions exact or with a +-5 cm roadside-sensor jitter; the ego's log of that track.
std::vector<EgoState> AcceleratingEgoLog(bool jitter) {
  const Map map = ReadLanelet2Map(kFixture + "maps/.TestScenarioForScripts.osm", RecordingInfo{});
  std::string csv = "track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy,psi_rad,length,width\n";
  for (int k = 0; k < 60; ++k) {
    const double t = 0.1 * k;
    const double noise = jitter ? 0.05 * ((k * 7) % 3 == 0 ? 1 : -1) * ((k * 37) % 5) / 4.0 : 0.0;
    csv += "1," + std::to_string(k + 1) + "," + std::to_string(100 * (k + 1)) + ",car," +
           std::to_string(1.0 + 5.0 * t + 0.5 * t * t + noise) + ",2.5," + std::to_string(5.0 + t) +
           ",0,0,4,1.8\n";
  }
  const std::vector<Scenario> scenes = ImportTracksText(csv, map, "accel");
  return scenes.empty() ? std::vector<EgoState>{} : scenes[0].expert_log;
}

TEST(InteractionImportTest, EgoAccelerationIsTheSecondDerivativeOfTheRecordedPositions) {
  // A cubic fit is exact for a quadratic: 1 m/s^2 at every frame, the ends included.
  const std::vector<EgoState> exact = AcceleratingEgoLog(false);
  ASSERT_EQ(exact.size(), 60u);
  for (const EgoState& e : exact) EXPECT_NEAR(e.ax, 1.0, 1e-6) << e.time;
  // With the jitter, a 3 s fit keeps it within 0.2 m/s^2 (a 1 s fit, as before 2026-12-23, is
  // off by up to 0.97 m/s^2: the second derivative amplifies position noise).
  const std::vector<EgoState> jittered = AcceleratingEgoLog(true);
  ASSERT_EQ(jittered.size(), 60u);
  for (const EgoState& e : jittered) EXPECT_NEAR(e.ax, 1.0, 0.2) << e.time;
  EXPECT_NEAR(jittered[10].vx, 6.0, 0.1);
}

TEST(InteractionImportTest, TafBwScenesLineUpWithTheMap) {
  ImportReport report;
  const std::vector<Scenario> scenes = ImportInteractionDataset(kTafBw, {}, &report);
  EXPECT_EQ(report.files_read, 26);
  EXPECT_TRUE(report.file_errors.empty()) << report.file_errors[0];
  EXPECT_GE(scenes.size(), 10u);
  EXPECT_EQ(report.scenarios_kept, static_cast<int>(scenes.size()));
  int on = 0, total = 0, aligned = 0, samples = 0;
  EXPECT_EQ(report.scenarios_made(), report.scenarios_kept + report.scenarios_filtered);
  EXPECT_GT(report.windows_skipped.size(), 0u);  // some recorded cars wait or park
  for (const Scenario& s : scenes) {
    // Junctions found where lanes cross, drivable; egos of moving windows start forwards.
    EXPECT_GE(s.map.intersections.size(), 1u) << s.id;
    // k733's map leaves one lane of its south-west approach unmapped between two virtual lines:
    // one drivable strip more.
    const size_t strips = s.id.rfind("k733", 0) == 0 ? 1 : 0;
    EXPECT_EQ(s.map.drivable_area.size(), s.map.lanes.size() + s.map.intersections.size() + strips)
        << s.id;
    EXPECT_GT(s.ego_initial.vx, -0.5) << s.id;
    EXPECT_TRUE(s.map.InDrivableArea(s.ego_vehicle.BoxAt(s.ego_initial.pose).center)) << s.id;
    // meta_data.csv: speedLimit_kmh 50 at both intersections.
    for (const Lane& lane : s.map.lanes) ASSERT_NEAR(lane.speed_limit, 50.0 / 3.6, 1e-9) << s.id;
    EXPECT_FALSE(s.route.lane_ids.empty()) << s.id;
    for (const Agent& a : s.agents) {
      if (a.type != AgentType::kVehicle || !a.ValidAt(s.start_frame())) continue;
      ++total;
      on += s.map.InDrivableArea(a.states[s.start_frame()].position());
    }
    // The expert drives along its lanes: heading within 30 degrees of the nearest lane.
    for (size_t k = s.start_frame(); k < s.expert_log.size(); k += 10) {
      const Pose2& p = s.expert_log[k].pose;
      if (std::abs(s.expert_log[k].vx) < 2.0) continue;
      const int lane = s.map.NearestLane(p.position(), p.heading, 3.0);
      ++samples;
      if (lane == -1) continue;
      const Polyline& c = s.map.FindLane(lane)->centerline;
      aligned += std::abs(WrapAngle(c.HeadingAt(c.Project(p.position()).arc_length) - p.heading)) <
                 kPi / 6;
    }
  }
  EXPECT_GE(on, 0.85 * total) << on << " of " << total;
  EXPECT_GE(aligned, 0.85 * samples) << aligned << " of " << samples;
}

// Two eastbound lanelets (y 0..3 and y 6..9) whose facing bounds are 3 m apart: the strip
// between them is road when both facing lines are virtual, not when one is a road border.
std::string TwoLaneletOsm(const std::string& facing_type) {
  const auto node = [](int id, double x, double y) {
    const double deg = 180.0 / kPi / 6378137.0;
    return "<node id='" + std::to_string(id) + "' lat='" + std::to_string(y * deg) + "' lon='" +
           std::to_string(x * deg) + "'/>\n";
  };
  std::string osm = "<osm>\n";
  const double ys[] = {0.0, 3.0, 6.0, 9.0};
  for (int i = 0; i < 4; ++i) osm += node(2 * i + 1, 0.0, ys[i]) + node(2 * i + 2, 40.0, ys[i]);
  const std::string types[] = {"road_border", "virtual", facing_type, "road_border"};
  for (int i = 0; i < 4; ++i) {
    osm += "<way id='" + std::to_string(10 + i) + "'><nd ref='" + std::to_string(2 * i + 1) +
           "'/><nd ref='" + std::to_string(2 * i + 2) + "'/><tag k='type' v='" + types[i] +
           "'/></way>\n";
  }
  for (int i = 0; i < 2; ++i) {
    osm += "<relation id='" + std::to_string(20 + i) + "'><member type='way' ref='" +
           std::to_string(11 + 2 * i) + "' role='left'/><member type='way' ref='" +
           std::to_string(10 + 2 * i) + "' role='right'/><tag k='type' v='lanelet'/></relation>\n";
  }
  return osm + "</osm>\n";
}

TEST(InteractionImportTest, StripBetweenVirtualLinesIsDrivable) {
  const fs::path path =
      fs::temp_directory_path() / ("g2dp_ia_strip_" + std::to_string(getpid()) + ".osm");
  std::ofstream(path) << TwoLaneletOsm("virtual");
  const Map open = ReadLanelet2Map(path.string(), RecordingInfo{});
  std::ofstream(path) << TwoLaneletOsm("road_border");
  const Map closed = ReadLanelet2Map(path.string(), RecordingInfo{});
  fs::remove(path);
  ASSERT_EQ(open.lanes.size(), 2u);
  EXPECT_EQ(open.drivable_area.size(), 3u);  // two lanes and the strip
  EXPECT_TRUE(open.InDrivableArea({20.0, 4.5}));
  EXPECT_EQ(closed.drivable_area.size(), 2u);
  EXPECT_FALSE(closed.InDrivableArea({20.0, 4.5}));
  EXPECT_NEAR(closed.DistanceToDrivableArea({20.0, 4.5}), 1.5, 1e-2);  // 6-digit lat/lon
}

class InteractionBadInputTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("g2dp_ia_bad_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    map_ = ReadLanelet2Map(kFixture + "maps/.TestScenarioForScripts.osm", RecordingInfo{});
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string ErrorOf(const std::string& csv) {
    const std::string path = (dir_ / "vehicle_tracks_000.csv").string();
    std::ofstream(path) << csv;
    try {
      ImportInteractionTracks(path, map_, RecordingInfo{}, "bad");
    } catch (const ScenarioFormatError& e) {
      return e.what();
    }
    return "no error";
  }
  fs::path dir_;
  Map map_;
};

TEST_F(InteractionBadInputTest, ErrorsNameFileLineAndColumn) {
  const std::string header = "track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy\n";
  EXPECT_NE(ErrorOf("track_id,frame_id,timestamp_ms,agent_type,x,vx,vy\n1,1,100,car,1,2,3\n")
                .find("vehicle_tracks_000.csv:1: has no column 'y'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(header + "1,1,100,car,1,2,3,0\n1,2,200,car,x1,2,3,0\n")
                .find("vehicle_tracks_000.csv:3: column 'x': not a finite number 'x1'"),
            std::string::npos);
  // An unknown type is a warning (interaction_signals_test.cc), not an error.
  EXPECT_EQ(ErrorOf(header + "1,1,100,tram,1,2,3,0\n"), "no error");
  EXPECT_NE(ErrorOf(header + "1,1,100,car,1,2,3,0\n1,2,250,car,1,2,3,0\n")
                .find(":3: timestamp 250 ms is not on the 10"),
            std::string::npos);
  EXPECT_NE(ErrorOf(header + "1,1,100,car,1,2,3\n").find(":2: has 7 fields, the header 8"),
            std::string::npos);
  EXPECT_NE(ErrorOf(header + "1,2,200,car,1,2,3,0\n1,1,100,car,1,2,3,0\n").find("back in time"),
            std::string::npos);
  // Psi, length and width are optional (pedestrian files have none).
  EXPECT_EQ(ErrorOf(header + "1,1,100,pedestrian,1,2,0,1\n"), "no error");
}

TEST_F(InteractionBadInputTest, MalformedMapAndDatasetSkipsBadFiles) {
  const fs::path root = dir_ / "set";
  fs::create_directories(root / "maps");
  fs::create_directories(root / "recorded_trackfiles" / "rec");
  fs::copy_file(kFixture + "maps/.TestScenarioForScripts.osm", root / "maps" / "rec.osm");
  fs::copy_file(kFixture + "recorded_trackfiles/.TestScenarioForScripts/vehicle_tracks_000.csv",
                root / "recorded_trackfiles" / "rec" / "vehicle_tracks_000.csv");
  std::ofstream(root / "recorded_trackfiles" / "rec" / "vehicle_tracks_001.csv")
      << "track_id,frame_id\n1,1\n";
  InteractionImportOptions options;
  options.history_frames = 10;
  options.min_ego_future_s = 3.0;
  ImportReport report;
  const std::vector<Scenario> scenes = ImportInteractionDataset(root.string(), options, &report);
  EXPECT_EQ(report.files_read, 2);
  ASSERT_EQ(report.file_errors.size(), 1u);
  EXPECT_NE(report.file_errors[0].find("vehicle_tracks_001.csv:1: has no column"),
            std::string::npos);
  EXPECT_FALSE(scenes.empty());

  std::ofstream(root / "maps" / "broken.osm") << "<osm><node id='1' lat='0' lon='0'/><way id='2'>";
  try {
    ReadLanelet2Map((root / "maps" / "broken.osm").string(), RecordingInfo{});
    ADD_FAILURE() << "malformed OSM read";
  } catch (const ScenarioFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.osm:1: malformed XML"), std::string::npos)
        << e.what();
  }
  std::ofstream(root / "maps" / "odd.osm")
      << "<osm>\n<node id='1' lat='0' lon='0'/>\n<area id='7'/>\n</osm>\n";
  try {
    ReadLanelet2Map((root / "maps" / "odd.osm").string(), RecordingInfo{});
    ADD_FAILURE() << "unknown OSM element read";
  } catch (const ScenarioFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("odd.osm:3: <area id='7'> is an unknown element"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace g2dp
