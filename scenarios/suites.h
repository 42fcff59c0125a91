// The built-in procedural suites and their parallel, deterministic generation.
//
//   train      250 per nuPlan type + 170 per interPlan type (4010), seed 20260001
//   val        20 per nuPlan type (280, like Test14-random), seed 20260002
//   hard       12 per nuPlan type (168) from the hard pool (difficulty 1): of pool_factor x 12
//              candidates per type, the lowest-scoring under a ScenarioScorer (the command line
//              plugs in the IDM planner's closed-loop nuPlan score), seed 20260003
//   interplan  30 per interPlan type (90), seed 20260004
//   tune       the hard recipe (168) with seed 20260005: the only suite hyperparameters are
//              chosen on; the others report
//   train_dr   the train recipe (4010) with procedural domain randomisation (lane widths,
//              traffic density, coarse map polylines, agent tracking noise;
//              domain_randomization.h), seed 20260006
//   hard_large the hard recipe with 36 per nuPlan type (504), seed 20260007: a reporting suite
//              sized for 3-point effects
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

// Score of a candidate in [0, 1], lower = harder: a pool suite keeps the lowest-scoring candidates
// of each type. scenarios/ knows no planner, so the caller supplies it (the command line: the
// IDM planner's nuPlan score in closed loop, experiments/cli/cmd_scenarios_generate.cc).
using ScenarioScorer = std::function<double(const Scenario&)>;

struct SuiteRunOptions {
  int threads = 1;
  int count = 0;          // per type, 0 = the suite's counts
  ScenarioScorer scorer;  // required when pool_factor > 1
  // Called from worker threads, concurrently, for every accepted scenario (must be thread-safe).
  std::function<void(const GeneratedScenario& generated)> sink;
  // Called from the calling thread about once a second: done, total.
  std::function<void(int done, int total)> progress;
};

// One candidate of a pool suite: its score (NaN when no acceptable draw was found or the scorer
// threw) and whether the selection kept it.
struct CandidateScore {
  std::string id;
  std::string type;
  double score = 0.0;
  bool kept = false;
  std::string problem;  // why the score is NaN
};

struct SuiteRunResult {
  std::vector<std::string> ids;            // accepted scenario ids, in suite order
  std::vector<std::string> failures;       // no acceptable draw, or the sink threw
  int attempts = 0;                        // draws over all scenarios
  std::vector<CandidateScore> candidates;  // pool suites: every candidate, in candidate order
  double selection_seconds = 0.0;          // pool suites: generating and scoring the candidates
};

// Generates the suite in parallel (std::thread workers over scenario indices). For pool suites it
// first generates and scores pool_factor x count candidates per type, keeps the `count` lowest
// scores per type (ties: candidate order), then regenerates the kept ones (bit-identical) for the
// sink. Throws std::invalid_argument for a pool suite without a scorer.
SuiteRunResult GenerateSuite(const SuiteSpec& spec, const SuiteRunOptions& options);

}  // namespace g2dp
