// The built-in procedural suites and their parallel, deterministic generation.
//
//   train      250 per nuPlan type + 170 per interPlan type (4010), seed 20260001
//   val        20 per nuPlan type (280, like Test14-random), seed 20260002
//   hard       12 per nuPlan type (168) from the hard pool (difficulty 1), selected as the
//              lowest-scoring candidates under a pluggable ScenarioScorer, seed 20260003
//   interplan  30 per interPlan type (90), seed 20260004
//
// Scenario i of type T is named "<suite>_<T>_<i:04d>" and generated from
// DeriveSeed(suite seed, name, attempt), so the suite is bit-identical for any thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "scenarios/scenario_generator.h"

namespace g2dp {

struct SuiteSpec {
  std::string name;
  std::uint64_t seed = 0;
  std::vector<std::pair<std::string, int>> counts;  // type -> scenarios
  GeneratorOptions generator;
  int pool_factor = 1;  // > 1: generate this many candidates per kept scenario and select
};

const std::vector<std::string>& BuiltinSuiteNames();
// Throws std::invalid_argument naming the near miss for an unknown suite.
SuiteSpec BuiltinSuite(const std::string& name);

struct SuiteEntry {
  std::string id;
  std::string type;
};
// The scenario names of a suite; `count` > 0 keeps only the first `count` per type.
std::vector<SuiteEntry> SuiteEntries(const SuiteSpec& spec, int count = 0);

// Difficulty of a scenario in [0, 1], lower = harder. The hard suite keeps the lowest-scoring
// candidates of each type. The evaluation layer supplies "IDM planner's nuPlan score" (see
// experiments/cmd_scenarios_generate.cc); HeuristicDifficulty is the stand-in without it.
using ScenarioScorer = std::function<double(const Scenario&)>;
// min(1, smallest time headway of the expert to anything ahead / 3 s) x max(0.2, 1 - n / 40),
// n = agents within 30 m of the ego at the start.
double HeuristicDifficulty(const Scenario& scenario);

struct SuiteRunOptions {
  int threads = 1;
  int count = 0;          // per type, 0 = the suite's counts
  ScenarioScorer scorer;  // used when pool_factor > 1 (HeuristicDifficulty when empty)
  // Called from worker threads, concurrently, for every accepted scenario (must be thread-safe).
  std::function<void(const GeneratedScenario& generated)> sink;
  // Called from the calling thread about once a second: done, total.
  std::function<void(int done, int total)> progress;
};

struct SuiteRunResult {
  std::vector<std::string> ids;       // accepted scenario ids, in suite order
  std::vector<std::string> failures;  // GenerationError messages
  int attempts = 0;                   // draws over all scenarios
};

// Generates the suite in parallel (std::thread workers over scenario indices). For pool suites it
// first scores pool_factor x count candidates per type, then regenerates the kept ones for the
// sink.
SuiteRunResult GenerateSuite(const SuiteSpec& spec, const SuiteRunOptions& options);

}  // namespace g2dp
