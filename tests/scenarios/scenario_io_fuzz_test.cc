// Fuzz-style robustness: truncated and byte-mutated scenario files (deterministic seed) are
// either read or rejected with ScenarioFormatError, never a crash or another exception.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "scenarios/scenario_io.h"
#include "scenarios/validation.h"
#include "tests/scenarios/test_scenes_util.h"

namespace g2dp {
namespace {

namespace fs = std::filesystem;

struct Outcome {
  int read = 0;
  int rejected = 0;
};

// Reads `bytes` as the file `path`; a successful read is also validated and written back.
void TryRead(const std::string& path, const std::string& bytes, Outcome* outcome) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  try {
    const Scenario s = ReadScenario(path);
    ValidateScenario(s);
    WriteScenario(s, path + ".back.json");
    ++outcome->read;
  } catch (const ScenarioFormatError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    ++outcome->rejected;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "unexpected exception: " << e.what();
  }
}

std::string Mutate(const std::string& text, std::mt19937& rng) {
  std::string out = text;
  std::uniform_int_distribution<size_t> pos(0, out.size() - 1);
  const char* const kAlphabet = "0123456789-.eE,:[]{}\"ntfaluxyz \n\\";
  std::uniform_int_distribution<int> pick(0, 33);
  switch (rng() % 4) {
    case 0:  // replace a byte with a JSON-ish character
      out[pos(rng)] = kAlphabet[pick(rng)];
      break;
    case 1:  // replace a byte with any byte
      out[pos(rng)] = static_cast<char>(rng() & 0xff);
      break;
    case 2:  // delete a run
      out.erase(pos(rng), 1 + rng() % 8);
      break;
    default:  // duplicate a run
    {
      const size_t p = pos(rng);
      out.insert(p, out.substr(p, 1 + rng() % 16));
    }
  }
  return out;
}

class ScenarioFuzzTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("g2dp_scenario_fuzz_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    Scenario s = testing_util::MakeRichScenario();
    s.num_frames = 36;  // a shorter scene keeps hundreds of reads fast
    for (Agent& a : s.agents) a.states.resize(s.num_frames);
    s.expert_log.resize(s.num_frames);
    s.map.traffic_lights[0].states.resize(s.num_frames);
    text_ = ScenarioToJson(s).dump();
    WriteScenario(s, (dir_ / "valid.json.gz").string());
    std::ifstream in(dir_ / "valid.json.gz", std::ios::binary);
    gz_.assign(std::istreambuf_iterator<char>(in), {});
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
  std::string text_;
  std::string gz_;
};

TEST_F(ScenarioFuzzTest, TruncationsAreRejectedCleanly) {
  std::mt19937 rng(20261213);
  Outcome outcome;
  const std::string path = (dir_ / "truncated.json").string();
  for (int i = 0; i < 150; ++i) {
    TryRead(path, text_.substr(0, rng() % text_.size()), &outcome);
  }
  EXPECT_EQ(outcome.read, 0);  // a JSON object cut anywhere is never complete
  EXPECT_EQ(outcome.rejected, 150);
}

TEST_F(ScenarioFuzzTest, ByteMutationsAreReadOrRejected) {
  std::mt19937 rng(7);
  Outcome outcome;
  const std::string path = (dir_ / "mutated.json").string();
  for (int i = 0; i < 300; ++i) TryRead(path, Mutate(text_, rng), &outcome);
  EXPECT_EQ(outcome.read + outcome.rejected, 300);
  EXPECT_GT(outcome.rejected, 100);  // most mutations break something
  EXPECT_GT(outcome.read, 0);        // some only change a digit
}

TEST_F(ScenarioFuzzTest, GzipTruncationsAndMutationsAreRejectedCleanly) {
  std::mt19937 rng(11);
  Outcome outcome;
  const std::string path = (dir_ / "broken.json.gz").string();
  for (int i = 0; i < 60; ++i) TryRead(path, gz_.substr(0, rng() % gz_.size()), &outcome);
  for (int i = 0; i < 60; ++i) TryRead(path, Mutate(gz_, rng), &outcome);
  EXPECT_EQ(outcome.read + outcome.rejected, 120);
  EXPECT_GT(outcome.rejected, 60);
}

}  // namespace
}  // namespace g2dp
