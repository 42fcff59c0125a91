// Scenario files: round trips (JSON, gzip), bad input errors naming file and field, atomic
// writes and suites.
#include "scenarios/scenario_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

#include "tests/scenarios/test_scenes_util.h"

namespace g2dp {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing_util::ExpectScenariosEqual;
using testing_util::MakeRichScenario;

class ScenarioIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("g2dp_scenario_io_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string PathOf(const std::string& name) const { return (dir_ / name).string(); }
  std::string WriteText(const std::string& name, const std::string& text) const {
    const std::string path = PathOf(name);
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  fs::path dir_;
};

TEST_F(ScenarioIoTest, JsonRoundTripIsIdentical) {
  const Scenario original = MakeRichScenario();
  const json j = ScenarioToJson(original);
  EXPECT_EQ(j["format_version"], 1);
  ExpectScenariosEqual(original, ScenarioFromJson(j, "memory"));
  // Through text as well (shortest round-trip number formatting).
  ExpectScenariosEqual(original, ScenarioFromJson(json::parse(j.dump()), "memory"));
}

TEST_F(ScenarioIoTest, FileRoundTripPlainAndGzip) {
  const Scenario original = MakeRichScenario();
  const std::string plain = PathOf("scene.json");
  const std::string gz = PathOf("scene.json.gz");
  WriteScenario(original, plain);
  WriteScenario(original, gz);
  ExpectScenariosEqual(original, ReadScenario(plain));
  ExpectScenariosEqual(original, ReadScenario(gz));
  std::ifstream in(gz, std::ios::binary);
  unsigned char magic[2] = {0, 0};
  in.read(reinterpret_cast<char*>(magic), 2);
  EXPECT_EQ(magic[0], 0x1f);
  EXPECT_EQ(magic[1], 0x8b);
  EXPECT_LT(fs::file_size(gz) * 3, fs::file_size(plain));
}

TEST_F(ScenarioIoTest, RoundTripWithoutExpertLogOrGoalRegion) {
  Scenario original = MakeRichScenario();
  original.expert_log.clear();
  original.route.goal_region.reset();
  original.map.traffic_lights[0].states.clear();
  original.tags.clear();
  const std::string path = PathOf("bare.json");
  WriteScenario(original, path);
  const Scenario back = ReadScenario(path);
  ExpectScenariosEqual(original, back);
  EXPECT_FALSE(back.has_expert_log());
  EXPECT_FALSE(back.route.goal_region.has_value());
}

TEST_F(ScenarioIoTest, PickupZonesRoundTripAndAreOptional) {
  const Scenario rich = MakeRichScenario();
  ASSERT_EQ(rich.map.pickup_zones.size(), 1u);
  const std::string path = PathOf("pudo.json.gz");
  WriteScenario(rich, path);
  const Scenario back = ReadScenario(path);
  ASSERT_EQ(back.map.pickup_zones.size(), 1u);
  EXPECT_EQ(back.map.pickup_zones[0].id, 41);
  EXPECT_EQ(back.map.pickup_zones[0].polygon, rich.map.pickup_zones[0].polygon);
  // A map without zones omits the key (older files read unchanged) and reads back empty.
  Scenario bare = rich;
  bare.map.pickup_zones.clear();
  const json j = ScenarioToJson(bare);
  EXPECT_FALSE(j["map"].contains("pickup_zones"));
  EXPECT_TRUE(ScenarioFromJson(j, "memory").map.pickup_zones.empty());
  ExpectScenariosEqual(bare, ScenarioFromJson(j, "memory"));
}

TEST_F(ScenarioIoTest, ReadBuildsTheLaneIndex) {
  const std::string path = PathOf("index.json.gz");
  WriteScenario(MakeRichScenario(), path);
  const Scenario back = ReadScenario(path);
  ASSERT_NE(back.map.FindLane(4), nullptr);
  EXPECT_EQ(back.map.FindLane(4)->predecessors, std::vector<int>{3});
  EXPECT_EQ(back.map.LightState(3, 50), TrafficLightState::kRed);
}

// One bad-input case: an edit of the valid JSON text and what the error must mention.
struct BadCase {
  std::string name;
  std::function<void(json&)> edit;
  std::string expected_field;
};

TEST_F(ScenarioIoTest, BadInputErrorsNameFileAndField) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<BadCase> cases = {
      {"missing_dt", [](json& j) { j.erase("dt"); }, "'/dt' is missing"},
      {"missing_lane_width", [](json& j) { j["map"]["lanes"][2].erase("width"); },
       "/map/lanes/2/width"},
      {"wrong_type", [](json& j) { j["agents"][0]["length"] = "long"; }, "/agents/0/length"},
      {"wrong_type_array", [](json& j) { j["map"]["lanes"] = 3; }, "/map/lanes"},
      {"short_states", [](json& j) { j["agents"][1]["states"].erase(5); }, "/agents/1/states"},
      {"short_valid", [](json& j) { j["agents"][1]["valid"] = "0101"; }, "/agents/1/valid"},
      {"bad_state_row",
       [](json& j) {
         j["agents"][2]["states"][7] = json::array({1, 2});
       },
       "/agents/2/states/7"},
      {"null_number", [](json& j) { j["agents"][0]["states"][3][1] = nullptr; },
       "/agents/0/states/3/1"},
      {"infinite", [inf](json& j) { j["ego_initial"]["vx"] = inf; }, "/ego_initial/vx"},
      {"non_monotonic_time",
       [](json& j) { j["expert_log"]["states"][9][0] = j["expert_log"]["states"][8][0]; },
       "/expert_log/states/9"},
      {"short_log", [](json& j) { j["expert_log"]["states"].erase(0); }, "/expert_log/states"},
      {"unknown_route_lane", [](json& j) { j["route"]["lane_ids"][1] = 99; }, "/route/lane_ids/1"},
      {"unknown_successor", [](json& j) { j["map"]["lanes"][0]["successors"][0] = 42; },
       "/map/lanes/0/successors/0"},
      {"unknown_neighbour", [](json& j) { j["map"]["lanes"][1]["left_neighbor"] = 77; },
       "/map/lanes/1/left_neighbor"},
      {"unknown_light_lane", [](json& j) { j["map"]["traffic_lights"][0]["lane_ids"][0] = 55; },
       "/map/traffic_lights/0/lane_ids/0"},
      {"bad_light_letter",
       [](json& j) { j["map"]["traffic_lights"][0]["states"] = std::string(61, 'X'); },
       "/map/traffic_lights/0/states"},
      {"unknown_version", [](json& j) { j["format_version"] = 2; }, "/format_version"},
      {"missing_version", [](json& j) { j.erase("format_version"); }, "/format_version"},
      {"negative_width", [](json& j) { j["agents"][3]["width"] = -0.5; }, "/agents/3/width"},
      {"negative_frames", [](json& j) { j["num_frames"] = -4; }, "/num_frames"},
      {"negative_history", [](json& j) { j["history_frames"] = -1; }, "/history_frames"},
      {"negative_lane_width", [](json& j) { j["map"]["lanes"][0]["width"] = -3.5; },
       "/map/lanes/0/width"},
      {"zero_dt", [](json& j) { j["dt"] = 0.0; }, "/dt"},
      {"unknown_agent_type", [](json& j) { j["agents"][0]["type"] = "vehicel"; }, "/agents/0/type"},
      {"unknown_key", [](json& j) { j["agnets"] = j["agents"]; }, "did you mean 'agents'"},
      {"duplicate_lane", [](json& j) { j["map"]["lanes"][1]["id"] = 1; }, "/map/lanes/1/id"},
      {"duplicate_agent", [](json& j) { j["agents"][1]["id"] = 101; }, "/agents/1/id"},
      {"short_polygon",
       [](json& j) {
         j["map"]["drivable_area"][0].erase(0);
         j["map"]["drivable_area"][0].erase(0);
       },
       "/map/drivable_area/0"},
      {"negative_seed", [](json& j) { j["seed"] = -3; }, "/seed"},
      {"duplicate_pickup_zone",
       [](json& j) { j["map"]["pickup_zones"].push_back(j["map"]["pickup_zones"][0]); },
       "/map/pickup_zones/1/id"},
      {"pickup_zone_not_array", [](json& j) { j["map"]["pickup_zones"] = 1; }, "/map/pickup_zones"},
      {"goal_pose_type", [](json& j) { j["route"]["goal"]["heading"] = true; },
       "/route/goal/heading"},
  };
  const json valid = ScenarioToJson(MakeRichScenario());
  for (const BadCase& c : cases) {
    json j = valid;
    c.edit(j);
    const std::string path = WriteText(c.name + ".json", j.dump());
    try {
      ReadScenario(path);
      ADD_FAILURE() << c.name << ": read without error";
    } catch (const ScenarioFormatError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(c.name + ".json"), std::string::npos) << c.name << ": " << message;
      EXPECT_NE(message.find(c.expected_field), std::string::npos) << c.name << ": " << message;
    }
  }
}

TEST_F(ScenarioIoTest, MalformedAndTruncatedFiles) {
  const std::string text = ScenarioToJson(MakeRichScenario()).dump();
  const std::string truncated = WriteText("truncated.json", text.substr(0, text.size() / 2));
  EXPECT_THROW(
      {
        try {
          ReadScenario(truncated);
        } catch (const ScenarioFormatError& e) {
          EXPECT_NE(std::string(e.what()).find("truncated.json: malformed JSON at byte"),
                    std::string::npos)
              << e.what();
          throw;
        }
      },
      ScenarioFormatError);
  const std::string huge = WriteText("huge.json", [&] {
    std::string t = text;
    const std::string key = "\"dt\":0.1";
    t.replace(t.find(key), key.size(), "\"dt\":1e999");
    return t;
  }());
  EXPECT_THROW(ReadScenario(huge), ScenarioFormatError);

  const std::string gz = PathOf("scene.json.gz");
  WriteScenario(MakeRichScenario(), gz);
  std::string bytes;
  {
    std::ifstream in(gz, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::string cut = WriteText("cut.json.gz", bytes.substr(0, bytes.size() * 2 / 3));
  try {
    ReadScenario(cut);
    ADD_FAILURE() << "truncated gzip read";
  } catch (const ScenarioFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("cut.json.gz"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadScenario(PathOf("absent.json")), ScenarioFormatError);
  EXPECT_THROW(ReadScenario(WriteText("array.json", "[1, 2]")), ScenarioFormatError);
}

TEST_F(ScenarioIoTest, FailedWriteKeepsTheOldFile) {
  const Scenario original = MakeRichScenario();
  for (const std::string name : {"keep.json", "keep.json.gz"}) {
    const std::string path = PathOf(name);
    WriteScenario(original, path);
    Scenario broken = original;
    broken.id = "broken";
    broken.agents[1].states[4].x = std::nan("");
    try {
      WriteScenario(broken, path);
      ADD_FAILURE() << "non-finite scenario written";
    } catch (const ScenarioFormatError& e) {
      EXPECT_NE(std::string(e.what()).find("/agents/1/states/4/0"), std::string::npos) << e.what();
    }
    ExpectScenariosEqual(original, ReadScenario(path));
  }
  int entries = 0;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
    ++entries;
  }
  EXPECT_EQ(entries, 2);
}

TEST_F(ScenarioIoTest, WriteCreatesFoldersAndReplacesFiles) {
  Scenario s = MakeRichScenario();
  const std::string path = PathOf("a/b/scene.json");
  WriteScenario(s, path);
  s.id = "second";
  WriteScenario(s, path);
  EXPECT_EQ(ReadScenario(path).id, "second");
}

TEST_F(ScenarioIoTest, SuitesFromFoldersAndIndexFiles) {
  Scenario s = MakeRichScenario();
  for (const std::string name : {"c.json", "a.json.gz", "b.json"}) {
    s.id = name;
    WriteScenario(s, PathOf(name));
  }
  WriteText("notes.txt", "not a scenario");
  const std::vector<std::string> sorted = ListSuiteFiles(dir_.string());
  ASSERT_EQ(sorted.size(), 3u);
  EXPECT_EQ(fs::path(sorted[0]).filename(), "a.json.gz");
  EXPECT_EQ(fs::path(sorted[2]).filename(), "c.json");

  WriteSuiteIndex(dir_.string(), "tiny", 7, {"c.json", "b.json"});
  const std::vector<std::string> indexed = ListSuiteFiles(dir_.string());
  ASSERT_EQ(indexed.size(), 2u);
  EXPECT_EQ(indexed[0], PathOf("c.json"));
  EXPECT_EQ(ReadScenario(indexed[1]).id, "b.json");
  EXPECT_EQ(ListSuiteFiles(PathOf("index.json")), indexed);
  const json index = json::parse(std::ifstream(PathOf("index.json")));
  EXPECT_EQ(index["suite"], "tiny");
  EXPECT_EQ(index["seed"], 7);

  EXPECT_EQ(ListSuiteFiles(PathOf("b.json")), std::vector<std::string>{PathOf("b.json")});
  EXPECT_THROW(ListSuiteFiles(PathOf("missing")), ScenarioFormatError);
  WriteText("bad_index.json", R"({"files": [3]})");
  EXPECT_THROW(ListSuiteFiles(PathOf("bad_index.json")), ScenarioFormatError);
}

}  // namespace
}  // namespace g2dp
