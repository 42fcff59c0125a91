// The generator is deterministic: the same (seed, id, type) gives the same bytes of JSON, and a
// suite is the same for any thread count.
#include <gtest/gtest.h>

#include <map>
#include <mutex>

#include "scenarios/scenario_generator.h"
#include "scenarios/scenario_io.h"
#include "scenarios/suites.h"

namespace g2dp {
namespace {

TEST(GeneratorDeterminism, SameSeedSameBytes) {
  const GeneratorOptions options;
  const GeneratedScenario a = GenerateScenario(options, "following_lane_with_lead", "det_0", 42);
  const GeneratedScenario b = GenerateScenario(options, "following_lane_with_lead", "det_0", 42);
  EXPECT_EQ(ScenarioToJson(a.scenario).dump(), ScenarioToJson(b.scenario).dump());
  const GeneratedScenario c = GenerateScenario(options, "following_lane_with_lead", "det_0", 43);
  EXPECT_NE(ScenarioToJson(a.scenario).dump(), ScenarioToJson(c.scenario).dump());
}

std::map<std::string, std::string> RunSuite(int threads) {
  SuiteSpec spec = BuiltinSuite("val");
  spec.counts = {
      {"changing_lane", 2}, {"starting_left_turn", 2}, {"waiting_for_pedestrian_to_cross", 1}};
  SuiteRunOptions options;
  options.threads = threads;
  std::mutex mutex;
  std::map<std::string, std::string> out;
  options.sink = [&](const GeneratedScenario& g) {
    const std::string text = ScenarioToJson(g.scenario).dump();
    std::lock_guard<std::mutex> lock(mutex);
    out[g.scenario.id] = text;
  };
  const SuiteRunResult result = GenerateSuite(spec, options);
  EXPECT_TRUE(result.failures.empty());
  EXPECT_EQ(result.ids.size(), out.size());
  return out;
}

TEST(GeneratorDeterminism, SuiteIndependentOfThreadCount) {
  const auto one = RunSuite(1);
  const auto three = RunSuite(3);
  ASSERT_EQ(one.size(), 5u);
  EXPECT_EQ(one, three);
}

TEST(GeneratorSuites, NamesCountsAndErrors) {
  EXPECT_GE(SuiteEntries(BuiltinSuite("train")).size(), 4000u);
  EXPECT_EQ(SuiteEntries(BuiltinSuite("val")).size(), 280u);
  EXPECT_GE(SuiteEntries(BuiltinSuite("hard")).size(), 140u);
  EXPECT_EQ(SuiteEntries(BuiltinSuite("interplan")).size(), 90u);
  // tune: hard's recipe, its own seed (so its scenarios are others than hard's).
  const SuiteSpec tune = BuiltinSuite("tune"), hard = BuiltinSuite("hard");
  EXPECT_GE(SuiteEntries(tune).size(), 140u);
  EXPECT_NE(tune.seed, hard.seed);
  EXPECT_EQ(tune.pool_factor, hard.pool_factor);
  EXPECT_EQ(tune.generator.difficulty, hard.generator.difficulty);
  EXPECT_EQ(SuiteEntries(tune).front().id, "tune_starting_left_turn_0000");
  EXPECT_EQ(SuiteEntries(BuiltinSuite("val"), 2).size(), 28u);
  EXPECT_EQ(SuiteEntries(BuiltinSuite("val")).front().id, "val_starting_left_turn_0000");
  try {
    BuiltinSuite("vall");
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("val"), std::string::npos);
  }
  EXPECT_THROW(GenerateScenario(GeneratorOptions{}, "no_such_type", "x", 1), std::invalid_argument);
}

TEST(GeneratorSuites, HardPoolKeepsLowestScores) {
  SuiteSpec spec = BuiltinSuite("hard");
  spec.counts = {{"stopping_with_lead", 2}};
  SuiteRunOptions options;
  options.threads = 2;
  std::map<std::string, double> scored;
  std::mutex mutex;
  // A scorer that prefers odd candidate indices: the kept ones must be exactly those.
  options.scorer = [&](const Scenario& sc) {
    const int index = std::stoi(sc.id.substr(sc.id.size() - 4));
    std::lock_guard<std::mutex> lock(mutex);
    scored[sc.id] = index % 2 ? 0.1 : 0.9;
    return scored[sc.id];
  };
  const SuiteRunResult result = GenerateSuite(spec, options);
  EXPECT_EQ(scored.size(), 6u);  // pool_factor 3 x 2
  ASSERT_EQ(result.ids.size(), 2u);
  EXPECT_EQ(result.ids[0], "hard_stopping_with_lead_0001");
  EXPECT_EQ(result.ids[1], "hard_stopping_with_lead_0003");
  // Every candidate is reported with its score; the kept ones are the two lowest (ties: order).
  ASSERT_EQ(result.candidates.size(), 6u);
  int kept = 0;
  for (const CandidateScore& c : result.candidates) {
    EXPECT_EQ(c.score, scored.at(c.id)) << c.id;
    EXPECT_EQ(c.kept, c.id == result.ids[0] || c.id == result.ids[1]) << c.id;
    kept += c.kept ? 1 : 0;
  }
  EXPECT_EQ(kept, 2);
}

TEST(GeneratorSuites, PoolSuiteWithoutScorerIsAnError) {
  SuiteSpec spec = BuiltinSuite("hard");
  spec.counts = {{"stopping_with_lead", 1}};
  try {
    GenerateSuite(spec, SuiteRunOptions{});
    ADD_FAILURE() << "generated a pool suite without a scorer";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'hard'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace g2dp
