// Near-miss suggestions, deterministic seeding and provenance.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <regex>
#include <set>

#include "core/near_miss.h"
#include "core/provenance.h"
#include "core/rng.h"

namespace g2dp {
namespace {

TEST(NearMissTest, EditDistance) {
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3);
  EXPECT_EQ(EditDistance("", "abc"), 3);
  EXPECT_EQ(EditDistance("abc", ""), 3);
  EXPECT_EQ(EditDistance("abc", "abc"), 0);
  EXPECT_EQ(EditDistance("scael", "scale"), 2);
}

TEST(NearMissTest, DidYouMeanAndJoin) {
  EXPECT_EQ(DidYouMean("scael", {"window", "scale"}), " (did you mean 'scale'?)");
  EXPECT_EQ(DidYouMean("zzzzzz", {"window", "scale"}), "");
  EXPECT_EQ(DidYouMean("x", {}), "");
  // Long names allow |name| / 3 edits.
  EXPECT_EQ(DidYouMean("occupancy_predictr_typ", {"occupancy_predictor_type"}),
            " (did you mean 'occupancy_predictor_type'?)");
  EXPECT_EQ(JoinNames({"a", "b", "c"}), "a, b, c");
  EXPECT_EQ(JoinNames({}), "");
}

TEST(RngTest, KnownValues) {
  EXPECT_EQ(Mix64(0), 0xe220a8397b1dcdafULL);                // first SplitMix64 output from state 0
  EXPECT_EQ(HashString(""), Mix64(0xcbf29ce484222325ULL));   // FNV-1a offset basis
  EXPECT_EQ(HashString("a"), Mix64(0xaf63dc4c8601ec8cULL));  // FNV-1a("a")
  EXPECT_EQ(DeriveSeed(5, "s1", 2), Mix64(5 ^ Mix64(HashString("s1") + 2)));
}

TEST(RngTest, DeterministicAndDistinct) {
  EXPECT_EQ(DeriveSeed(42, "scenario_7", 3), DeriveSeed(42, "scenario_7", 3));
  EXPECT_NE(DeriveSeed(42, "scenario_7", 3), DeriveSeed(42, "scenario_8", 3));
  EXPECT_NE(DeriveSeed(42, "scenario_7", 3), DeriveSeed(43, "scenario_7", 3));
  EXPECT_NE(DeriveSeed(42, "scenario_7", 3), DeriveSeed(42, "scenario_7", 4));
  std::set<std::uint64_t> seeds;
  for (int id = 0; id < 100; ++id) {
    for (std::uint64_t step = 0; step < 20; ++step) {
      seeds.insert(DeriveSeed(1, "s" + std::to_string(id), step));
    }
  }
  EXPECT_EQ(seeds.size(), 2000u);
  Rng a(DeriveSeed(1, "x", 0)), b(DeriveSeed(1, "x", 0));
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a(), b());
}

TEST(ProvenanceTest, FieldsAndJson) {
  const Provenance p = CurrentProvenance("g2dp eval --suite val");
  // 12 hex digits of HEAD at build time, "-dirty" when tracked files differed; "unknown" outside
  // a git checkout.
  EXPECT_TRUE(std::regex_match(p.git_revision, std::regex(R"(([0-9a-f]{12}(-dirty)?)|unknown)")))
      << p.git_revision;
  EXPECT_NE(p.build_type, "unknown");  // set from CMAKE_BUILD_TYPE
  EXPECT_FALSE(p.host.empty());
  EXPECT_FALSE(p.cpu.empty());
  EXPECT_GT(p.hardware_threads, 0);
  EXPECT_TRUE(std::regex_match(p.timestamp, std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)")))
      << p.timestamp;
  EXPECT_EQ(p.command_line, "g2dp eval --suite val");
  const nlohmann::json j = ProvenanceJson(p, "guidance:\n  scale: 0.5\n");
  EXPECT_EQ(j.at("git_revision"), p.git_revision);
  EXPECT_EQ(j.at("hardware_threads"), p.hardware_threads);
  EXPECT_EQ(j.at("command_line"), p.command_line);
  const YAML::Node config = YAML::Load(j.at("config").get<std::string>());
  EXPECT_DOUBLE_EQ(config["guidance"]["scale"].as<double>(), 0.5);
}

}  // namespace
}  // namespace g2dp
