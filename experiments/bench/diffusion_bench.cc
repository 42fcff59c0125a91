// Diffusion planner timings, one LibTorch thread, the shipped model size (DenoiserNetOptions
// defaults): one unguided planning call (features + 11 network evaluations + conversion) at
// S = 1 and S = 8, and its parts (feature building, scene encoding, the 11-NFE sampler).
#include <benchmark/benchmark.h>

#include <memory>

#include "diffusion/diffusion_planner.h"
#include "diffusion/expert_samples.h"
#include "diffusion/network_denoiser.h"
#include "scenarios/scenario_generator.h"

namespace g2dp {
namespace {

struct Fixture {
  Scenario scenario;
  PlannerInput input;
  DenoiserNet net{DenoiserNetOptions()};
  Fixture() {
    torch::set_num_threads(1);
    scenario = SimulateScenario(GeneratorOptions(), "high_magnitude_speed", "bench", 3).scenario;
    ExpertInputAt(scenario, scenario.start_frame() + 10, 21, &input);
    torch::manual_seed(1);
    torch::NoGradGuard no_grad;
    for (torch::Tensor& p : net->parameters()) p.normal_(0.0, 0.05);  // trained-like, non-zero
  }
};

Fixture& Shared() {
  static Fixture fixture;
  return fixture;
}

void BM_PlanUnguided(benchmark::State& state) {
  Fixture& f = Shared();
  DiffusionPlannerOptions options;
  options.num_samples = static_cast<int>(state.range(0));
  DiffusionPlanner planner(options, std::make_unique<NetworkDenoiser>(f.net));
  planner.Reset(f.scenario);
  double features = 0.0, sampling = 0.0, conversion = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(planner.Plan(f.input));
    features += planner.last_timings().features_ms;
    sampling += planner.last_timings().sampling_ms;
    conversion += planner.last_timings().conversion_ms;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["features_encode_ms"] = features / n;
  state.counters["sampling_ms"] = sampling / n;
  state.counters["conversion_ms"] = conversion / n;
  state.counters["plans_per_s"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PlanUnguided)->Arg(1)->Arg(8)->Unit(benchmark::kMillisecond);

void BM_Features(benchmark::State& state) {
  Fixture& f = Shared();
  FeatureBuilder builder;
  for (auto _ : state) benchmark::DoNotOptimize(builder.Build(f.input).lanes.data_ptr());
}
BENCHMARK(BM_Features)->Unit(benchmark::kMillisecond);

void BM_EncodeScene(benchmark::State& state) {
  Fixture& f = Shared();
  FeatureBuilder builder;
  const SceneFeatures features = builder.Build(f.input).Clone();
  NetworkDenoiser denoiser(f.net);
  for (auto _ : state) denoiser.Condition(features);
}
BENCHMARK(BM_EncodeScene)->Unit(benchmark::kMillisecond);

void BM_Sample11Nfe(benchmark::State& state) {
  Fixture& f = Shared();
  FeatureBuilder builder;
  NetworkDenoiser denoiser(f.net);
  denoiser.Condition(builder.Build(f.input));
  DpmSolverSampler sampler;
  SampleRequest request;
  request.num_samples = static_cast<int>(state.range(0));
  SampleResult result;
  for (auto _ : state) sampler.Sample(denoiser, request, nullptr, &result);
}
BENCHMARK(BM_Sample11Nfe)->Arg(1)->Arg(8)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace g2dp

BENCHMARK_MAIN();
