// Cost of the procedural generator: one accepted scenario (simulation of traffic and the expert
// for 17.1 s, acceptance checks, redraws included) per type family, and the val suite's mean per
// scenario. Goal: `g2dp scenarios generate --suite val` (280 scenarios) under a minute on 2 cores.
// Also the two closed-loop costs per scenario behind `generate --suite hard` (the IDM planner's
// score of every candidate) and `stats` (the expert log replayed through the metrics).
#include <benchmark/benchmark.h>

#include <string>

#include "evaluation/baseline_planners.h"
#include "evaluation/simulator.h"
#include "scenarios/scenario_generator.h"
#include "scenarios/scenario_types.h"
#include "scenarios/suites.h"

namespace g2dp {
namespace {

void BM_GenerateScenario(benchmark::State& state, const std::string& type) {
  const GeneratorOptions options;
  int i = 0;
  for (auto _ : state) {
    const GeneratedScenario g =
        GenerateScenario(options, type, "bench_" + std::to_string(i++), 20260002);
    benchmark::DoNotOptimize(g.scenario.agents.size());
  }
}
BENCHMARK_CAPTURE(BM_GenerateScenario, following_lane_with_lead, "following_lane_with_lead")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GenerateScenario, starting_left_turn, "starting_left_turn")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GenerateScenario, near_multiple_vehicles, "near_multiple_vehicles")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GenerateScenario, high_traffic, "high_traffic")->Unit(benchmark::kMillisecond);

// The first scenario of every val type, one thread: about the mean cost of a val scenario.
void BM_ValOnePerType(benchmark::State& state) {
  const SuiteSpec spec = BuiltinSuite("val");
  SuiteRunOptions options;
  options.count = 1;
  for (auto _ : state) {
    const SuiteRunResult r = GenerateSuite(spec, options);
    benchmark::DoNotOptimize(r.ids.size());
  }
  state.counters["scenarios"] = 14;
}
BENCHMARK(BM_ValOnePerType)->Unit(benchmark::kMillisecond);

// One hard-pool scenario per nuPlan type, generated once.
const std::vector<Scenario>& HardPoolScenarios() {
  static const std::vector<Scenario> scenarios = [] {
    std::vector<Scenario> out;
    const SuiteSpec spec = BuiltinSuite("hard");
    for (const std::string& type : NuplanScenarioTypes())
      out.push_back(GenerateScenario(spec.generator, type, "bench_" + type, spec.seed).scenario);
    return out;
  }();
  return scenarios;
}

// Closed loop (non-reactive, 15 s) plus metrics of a planner, averaged over the 14 types.
template <typename P>
void BM_ClosedLoopPerScenario(benchmark::State& state) {
  const std::vector<Scenario>& scenarios = HardPoolScenarios();
  const Simulator simulator;
  size_t i = 0;
  for (auto _ : state) {
    P planner;
    const SimulationResult r = simulator.RunAndEvaluate(scenarios[i++ % scenarios.size()], planner,
                                                        SimulationMode::kNonReactive);
    benchmark::DoNotOptimize(r.scores.score);
  }
}
// The hard suite's selection score of one candidate.
BENCHMARK_TEMPLATE(BM_ClosedLoopPerScenario, IdmPlanner)
    ->Name("BM_IdmScorePerCandidate")
    ->Iterations(28)
    ->Unit(benchmark::kMillisecond);
// `scenarios stats`: the expert log through the controller and the metrics.
BENCHMARK_TEMPLATE(BM_ClosedLoopPerScenario, LogReplayPlanner)
    ->Name("BM_ExpertReplayPerScenario")
    ->Iterations(28)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace g2dp

BENCHMARK_MAIN();
