// Fuzzing every reader on real files from ../shared/data (and the project's YAML): truncated and
// byte-mutated copies are either read or rejected with the reader's error naming the file (and,
// for formats with lines, the line), never another exception, a crash or a hang. Deterministic
// seeds. G2DP_FUZZ_CASES sets the cases per reader (default 200, the CI run); the long run under
// AddressSanitizer + UBSan is in docs/evaluation.md ("Fuzzed readers").
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>

#include "core/config.h"
#include "evaluation/simulator.h"
#include "scenarios/commonroad_importer.h"
#include "scenarios/interaction_importer.h"
#include "scenarios/scenario_generator.h"
#include "scenarios/scenario_io.h"
#include "scenarios/validation.h"

namespace g2dp {
namespace {

namespace fs = std::filesystem;

const std::string kData = G2DP_SHARED_DATA_DIR;
const std::string kCommonRoad2018b =
    kData + "/commonroad-io-fixtures/tests/test_scenarios/USA_US101-3_3_T-1.xml";
const std::string kCommonRoad2020a =
    kData + "/commonroad-io-fixtures/tests/test_scenarios/USA_Peach-4_8_T-1.xml";
const std::string kInteractionCsv =
    kData +
    "/interaction-fixture/recorded_trackfiles/.TestScenarioForScripts/vehicle_tracks_000.csv";
const std::string kInteractionOsm = kData + "/interaction-fixture/maps/.TestScenarioForScripts.osm";
const std::string kTafBwOsm = kData + "/taf-bw/datasets/maps/k733_2018-05-02.osm";

int CasesPerReader() {
  const char* env = std::getenv("G2DP_FUZZ_CASES");
  const int n = env ? std::atoi(env) : 0;
  return n > 0 ? n : 200;
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// 1 to 3 edits: a byte replaced by one of the format's characters or by any byte, a run deleted,
// a run duplicated.
std::string Mutate(const std::string& text, const std::string& alphabet, std::mt19937& rng) {
  std::string out = text;
  const int edits = 1 + static_cast<int>(rng() % 3);
  for (int e = 0; e < edits && !out.empty(); ++e) {
    const size_t p = rng() % out.size();
    switch (rng() % 4) {
      case 0:
        out[p] = alphabet[rng() % alphabet.size()];
        break;
      case 1:
        out[p] = static_cast<char>(rng() & 0xff);
        break;
      case 2:
        out.erase(p, 1 + rng() % 16);
        break;
      default:
        out.insert(p, out.substr(p, 1 + rng() % 32));
    }
  }
  return out;
}

// How a reader treats one file: it returns normally (read) or throws `Rejection` (rejected).
struct FuzzTarget {
  std::string name;       // e.g. "commonroad_2018b"
  std::string extension;  // of the temp file
  std::string base;       // the real file's bytes
  std::string alphabet;   // characters the format is made of
  bool has_lines = true;  // rejections must name a line
  std::function<void(const std::string& path)> read;
};

struct FuzzCounts {
  int cases = 0, read = 0, rejected = 0, unnamed_file = 0, unnamed_line = 0, other = 0;
  double slowest_s = 0.0;
};

// Every third case a truncation, the others mutations. Rejections are ScenarioFormatError or
// ConfigError; anything else counts as `other` (a finding).
template <typename... Rejection>
FuzzCounts Fuzz(const FuzzTarget& target, const fs::path& dir, int cases, std::uint32_t seed) {
  std::mt19937 rng(seed);
  FuzzCounts counts;
  const std::string path = (dir / ("case." + target.extension)).string();
  for (int i = 0; i < cases; ++i) {
    const std::string bytes = i % 3 == 0 ? target.base.substr(0, rng() % target.base.size())
                                         : Mutate(target.base, target.alphabet, rng);
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    ++counts.cases;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      target.read(path);
      ++counts.read;
    } catch (const std::exception& e) {
      const std::string what = e.what();
      if (!(dynamic_cast<const Rejection*>(&e) || ...)) {
        ++counts.other;
        ADD_FAILURE() << target.name << " case " << i << ": unexpected exception: " << what;
      } else {
        ++counts.rejected;
        if (what.find(path) == std::string::npos) {
          ++counts.unnamed_file;
          ADD_FAILURE() << target.name << " case " << i
                        << ": error does not name the file: " << what;
        } else if (target.has_lines && what.find(path + ":") == std::string::npos &&
                   what.find("line") == std::string::npos) {
          ++counts.unnamed_line;
          ADD_FAILURE() << target.name << " case " << i << ": error names no line: " << what;
        }
      }
    }
    counts.slowest_s =
        std::max(counts.slowest_s,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::printf("fuzz %s: %d cases, %d read, %d rejected, %d other, slowest %.3f s\n",
              target.name.c_str(), counts.cases, counts.read, counts.rejected, counts.other,
              counts.slowest_s);
  ::testing::Test::RecordProperty(target.name + "_cases", counts.cases);
  ::testing::Test::RecordProperty(target.name + "_rejected", counts.rejected);
  return counts;
}

class ReaderFuzzTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("g2dp_reader_fuzz_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Every case read or rejected cleanly, some of each, none slow (a hang shows as a slow case;
  // ctest's timeout stops a real one).
  void ExpectClean(const FuzzCounts& c, bool some_read = true) {
    EXPECT_EQ(c.read + c.rejected, c.cases);
    EXPECT_EQ(c.other + c.unnamed_file + c.unnamed_line, 0);
    EXPECT_GT(c.rejected, 0);
    if (some_read) {
      EXPECT_GT(c.read, 0);
    }
    EXPECT_LT(c.slowest_s, 30.0);
  }

  fs::path dir_;
};

const char* const kXmlAlphabet = "<>/=\"' 0123456789.-eE\nabcdefghijklmnopqrstuvwxyz";

void ImportCommonRoad(const std::string& path) {
  ImportReport report;
  for (const Scenario& s : ImportCommonRoadFile(path, {}, &report)) ValidateScenario(s);
}

TEST_F(ReaderFuzzTest, CommonRoad2018b) {
  const FuzzTarget target{"commonroad_2018b", "xml", ReadBytes(kCommonRoad2018b),
                          kXmlAlphabet,       true,  ImportCommonRoad};
  ExpectClean(Fuzz<ScenarioFormatError>(target, dir_, CasesPerReader(), 2018));
}

TEST_F(ReaderFuzzTest, CommonRoad2020a) {
  const FuzzTarget target{"commonroad_2020a", "xml", ReadBytes(kCommonRoad2020a),
                          kXmlAlphabet,       true,  ImportCommonRoad};
  ExpectClean(Fuzz<ScenarioFormatError>(target, dir_, CasesPerReader(), 2020));
}

TEST_F(ReaderFuzzTest, InteractionCsv) {
  const Map map = ReadLanelet2Map(kInteractionOsm, RecordingInfo{});
  const FuzzTarget target{"interaction_csv",
                          "csv",
                          ReadBytes(kInteractionCsv),
                          "0123456789.,-eE\n\"abc ",
                          true,
                          [&map](const std::string& path) {
                            ImportReport report;
                            for (const Scenario& s : ImportInteractionTracks(
                                     path, map, RecordingInfo{}, "fuzz", {}, &report)) {
                              ValidateScenario(s);
                            }
                          }};
  ExpectClean(Fuzz<ScenarioFormatError>(target, dir_, CasesPerReader(), 3));
}

TEST_F(ReaderFuzzTest, Lanelet2Osm) {
  RecordingInfo info;
  info.origin_lat = 49.005306;  // the recording's meta_data.csv
  info.origin_lon = 8.4374089;
  const FuzzTarget target{
      "lanelet2_osm", "osm", ReadBytes(kTafBwOsm),
      kXmlAlphabet,   true,  [&info](const std::string& path) { ReadLanelet2Map(path, info); }};
  ExpectClean(Fuzz<ScenarioFormatError>(target, dir_, CasesPerReader(), 4));
}

// The reader's error for the map at `path` ("" when it reads).
std::string Lanelet2Error(const std::string& path) {
  try {
    ReadLanelet2Map(path, RecordingInfo{});
  } catch (const ScenarioFormatError& e) {
    return e.what();
  }
  return "";
}

// What the fuzzer found: pugixml read a garbage lat as 0 or a prefix ("4x9" as 4), and a node
// thousands of km away made a lane whose junction search, metre by metre, never ended.
TEST_F(ReaderFuzzTest, Lanelet2RejectsBadAndFarCoordinates) {
  const std::string path = (dir_ / "bad.osm").string();
  auto error_of = [&](const std::string& lat) -> std::string {
    std::ofstream(path, std::ios::trunc)
        << "<?xml version=\"1.0\"?>\n<osm>\n  <node id=\"1\" lat=\"" << lat
        << "\" lon=\"0.0\"/>\n</osm>\n";
    return Lanelet2Error(path);
  };
  EXPECT_NE(error_of("4x9").find(path + ":3:"), std::string::npos) << error_of("4x9");
  EXPECT_NE(error_of("abc").find("not a number"), std::string::npos);
  EXPECT_NE(error_of("95").find("not a number in"), std::string::npos);
  EXPECT_NE(error_of("0.5").find("km from the recording origin"), std::string::npos);  // 55 km
  // 44 km: the node passes (the map then has no lanelets).
  EXPECT_NE(error_of("0.4").find("no road lanelets"), std::string::npos) << error_of("0.4");
}

// A coordinate broken within the 50 km radius still made a bound kilometres long, whose junction
// search took 165 s under ASan: bounds longer than 2 km are rejected.
TEST_F(ReaderFuzzTest, Lanelet2RejectsKilometreLongBounds) {
  const std::string path = (dir_ / "long.osm").string();
  auto error_of = [&](double far_lat) -> std::string {
    std::ofstream(path, std::ios::trunc)
        << "<?xml version=\"1.0\"?>\n<osm>\n"
        << "<node id=\"1\" lat=\"0\" lon=\"0\"/><node id=\"2\" lat=\"" << far_lat
        << "\" lon=\"0\"/>\n<node id=\"3\" lat=\"0\" lon=\"0.00003\"/><node id=\"4\" lat=\""
        << far_lat << "\" lon=\"0.00003\"/>\n"
        << "<way id=\"10\"><nd ref=\"1\"/><nd ref=\"2\"/></way>\n"
        << "<way id=\"11\"><nd ref=\"3\"/><nd ref=\"4\"/></way>\n"
        << "<relation id=\"20\"><member type=\"way\" ref=\"10\" role=\"left\"/>"
        << "<member type=\"way\" ref=\"11\" role=\"right\"/>"
        << "<tag k=\"type\" v=\"lanelet\"/><tag k=\"subtype\" v=\"road\"/></relation>\n</osm>\n";
    return Lanelet2Error(path);
  };
  EXPECT_NE(error_of(0.03).find(path + ":7: <relation id='20'> has a bound"), std::string::npos)
      << error_of(0.03);                                                                 // 3.3 km
  EXPECT_EQ(error_of(0.001).find("has a bound"), std::string::npos) << error_of(0.001);  // 111 m
}

// What the fuzzer found under AddressSanitizer: a header naming a column twice left fewer
// columns than fields, so a row of that many fields passed the count check and was read out of
// bounds.
TEST_F(ReaderFuzzTest, InteractionCsvRejectsARepeatedColumn) {
  const std::string path = (dir_ / "repeated.csv").string();
  std::ofstream(path) << "track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy,x\n"
                      << "1,1,100,car,0,0,1,0\n";
  try {
    ImportInteractionTracks(path, Map{}, RecordingInfo{}, "fuzz");
    ADD_FAILURE() << "read";
  } catch (const ScenarioFormatError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":1: names column 'x' twice"), std::string::npos)
        << e.what();
  }
}

// A configuration as g2dp writes it into provenance.json (simulator and importer sections).
std::string ConfigYaml() {
  YAML::Node root;
  root["simulator"] = WriteOptions(SimulatorOptions{});
  root["commonroad"] = WriteOptions(CommonRoadImportOptions{});
  root["generator"] = WriteOptions(GeneratorOptions{});
  return YAML::Dump(root) + "\n";
}

TEST_F(ReaderFuzzTest, YamlConfig) {
  const FuzzTarget target{"yaml_config",
                          "yaml",
                          ConfigYaml(),
                          ":- []{}#'\"\n0123456789.eyesnotrufal",
                          true,
                          [](const std::string& path) {
                            const ConfigNode root = ConfigNode::FromFile(path);
                            ReadOptions<SimulatorOptions>(root.Child("simulator"));
                            ReadOptions<CommonRoadImportOptions>(root.Child("commonroad"));
                            ReadOptions<GeneratorOptions>(root.Child("generator"));
                          }};
  ExpectClean(Fuzz<ConfigError>(target, dir_, CasesPerReader(), 5));
}

TEST_F(ReaderFuzzTest, ScenarioJsonOfARealScene) {
  // The first CommonRoad 2018b scene, written as g2dp's scenario JSON.
  ImportReport report;
  const std::vector<Scenario> scenes = ImportCommonRoadFile(kCommonRoad2018b, {}, &report);
  ASSERT_FALSE(scenes.empty());
  const std::string json = ScenarioToJson(scenes.front()).dump();
  const FuzzTarget target{"scenario_json",
                          "json",
                          json,
                          "0123456789-.eE,:[]{}\"ntfalse \n\\",
                          false,
                          [](const std::string& path) {
                            const Scenario s = ReadScenario(path);
                            ValidateScenario(s);
                          }};
  ExpectClean(Fuzz<ScenarioFormatError>(target, dir_, CasesPerReader(), 6));
}

}  // namespace
}  // namespace g2dp
