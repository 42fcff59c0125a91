// Cost of the procedural generator: one accepted scenario (simulation of traffic and the expert
// for 17.1 s, acceptance checks, redraws included) per type family, and the val suite's mean per
// scenario. Goal: `g2dp scenarios generate --suite val` (280 scenarios) under a minute on 2 cores.
#include <benchmark/benchmark.h>

#include <string>

#include "scenarios/scenario_generator.h"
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

}  // namespace
}  // namespace g2dp

BENCHMARK_MAIN();
