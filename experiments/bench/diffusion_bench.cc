// Diffusion planner timings, one LibTorch thread: one unguided planning call (features + 11
// network evaluations + conversion) at S = 1 and S = 8, and its parts (feature building, scene
// encoding, the 11-NFE sampler); the plan from half-filled model inputs as the peer benchmark
// times Diffusion Planner (../shared/peer/dp_latency.py: 16 neighbours, 2 static objects, 35
// lanes, 12 route lanes filled), with its FLOPs and GFLOP/s; and OpenBLAS's single-thread matrix
// product rate, the limit those GFLOP/s compare with.
//
// The model is the `model` section of $G2DP_BENCH_MODEL (default
// experiments/configs/denoiser.yaml, the shipped size; experiments/configs/denoiser_dp_size.yaml
// gives Diffusion Planner's). Run from the repository root.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <memory>

#include "core/config.h"
#include "diffusion/diffusion_planner.h"
#include "diffusion/expert_samples.h"
#include "diffusion/network_denoiser.h"
#include "scenarios/scenario_generator.h"

namespace g2dp {
namespace {

DenoiserNetOptions BenchModel() {
  const char* file = std::getenv("G2DP_BENCH_MODEL");
  return ReadOptions<DenoiserNetOptions>(
      ConfigNode::FromFile(file != nullptr ? file : "experiments/configs/denoiser.yaml")
          .Child("model"));
}

struct Fixture {
  Scenario scenario;
  PlannerInput input;
  DenoiserNet net{BenchModel()};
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
  options.features = f.net->options().features();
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
  FeatureBuilder builder(f.net->options().features());
  for (auto _ : state) benchmark::DoNotOptimize(builder.Build(f.input).lanes.data_ptr());
}
BENCHMARK(BM_Features)->Unit(benchmark::kMillisecond);

void BM_EncodeScene(benchmark::State& state) {
  Fixture& f = Shared();
  FeatureBuilder builder(f.net->options().features());
  const SceneFeatures features = builder.Build(f.input).Clone();
  NetworkDenoiser denoiser(f.net);
  for (auto _ : state) denoiser.Condition(features);
}
BENCHMARK(BM_EncodeScene)->Unit(benchmark::kMillisecond);

void BM_Sample11Nfe(benchmark::State& state) {
  Fixture& f = Shared();
  FeatureBuilder builder(f.net->options().features());
  NetworkDenoiser denoiser(f.net);
  denoiser.Condition(builder.Build(f.input));
  DpmSolverSampler sampler;
  SampleRequest request;
  request.num_samples = static_cast<int>(state.range(0));
  request.num_poses = f.net->options().features().num_poses();
  SampleResult result;
  for (auto _ : state) sampler.Sample(denoiser, request, nullptr, &result);
}
BENCHMARK(BM_Sample11Nfe)->Arg(1)->Arg(8)->Unit(benchmark::kMillisecond);

// Filled slots of the peer benchmark's inputs (about half of each kind).
struct Slots {
  int neighbours = 16, statics = 2, lanes = 35, route_lanes = 12;
};

// Model inputs with the first `slots` rows of each kind random and non-zero, the rest padding.
SceneFeatures PeerLikeFeatures(const FeatureOptions& f, const Slots& slots) {
  torch::manual_seed(7);
  auto filled = [](std::vector<int64_t> shape, int rows) {
    torch::Tensor t = torch::zeros(shape);
    t.slice(1, 0, rows).uniform_(0.1, 1.0);
    return t;
  };
  SceneFeatures x;
  x.neighbours = filled({1, f.num_neighbours, f.frames(), kNeighbourChannels}, slots.neighbours);
  x.statics = filled({1, f.num_static, kStaticChannels}, slots.statics);
  x.lanes = filled({1, f.num_lanes, f.lane_points, kLaneChannels}, slots.lanes);
  x.lane_speed = filled({1, f.num_lanes, 2}, slots.lanes);
  x.route_lanes = filled({1, f.num_route_lanes, f.lane_points, kLaneChannels}, slots.route_lanes);
  x.ego_current = torch::tensor({{-0.5f, 0.0f, 1.0f, 0.0f}});
  if (f.ego_dynamics) x.ego_current = torch::cat({x.ego_current, torch::zeros({1, 2})}, 1);
  return x;
}

// FLOPs (2 per multiply-add) of one plan: the encoder on the filled slots, then `evaluations`
// decoder calls on `samples` trajectories, counting the linear layers and the attention products
// (normalisation and activations are left out; they are a few percent).
double PlanFlops(const DenoiserNetOptions& o, const Slots& slots, int samples, int evaluations) {
  const FeatureOptions& f = o.features();
  const double d = o.hidden(), r = o.mlp_ratio();
  auto mlp = [d](double in) { return in * d + d * d; };  // Linear(in, d), Linear(d, d)
  const double n = 1 + slots.neighbours + slots.statics + slots.lanes;  // context tokens
  double encoder = mlp(4) + slots.neighbours * mlp(f.frames() * kNeighbourChannels) +
                   slots.statics * mlp(kStaticChannels) +
                   slots.lanes * mlp(f.lane_points * kLaneChannels + 2) +
                   slots.route_lanes * mlp(f.lane_points * 4);
  encoder += o.encoder_layers() * (n * (4 * d * d + 2 * r * d * d) + 2 * n * n * d);
  encoder += o.decoder_layers() * n * 2 * d * d;  // cross-attention keys and values
  const double m = o.num_tokens(), per = o.poses_per_token() * 4;
  double decoder = 2 * d * d + o.decoder_layers() * 9 * d * d + 2 * d * d;  // time, modulations
  decoder += samples * (m * mlp(per) + m * d * per);
  decoder += samples * o.decoder_layers() *
             (4 * m * d * d + 2 * m * m * d + 2 * m * d * d + 2 * m * n * d + 2 * m * r * d * d);
  return 2.0 * (encoder + evaluations * decoder);
}

// One unguided plan (S = 1, 11 network evaluations) from half-filled model inputs, as the peer
// benchmark times Diffusion Planner: features given, no conversion. Arg 1: the linear layers on
// the packed kernel (diffusion/packed_linear.h, the default); 0: on LibTorch's linear.
void BM_PlanFromPeerInputs(benchmark::State& state) {
  PackedLinearImpl::SetEnabled(state.range(0) != 0);
  Fixture& f = Shared();
  const Slots slots;
  const SceneFeatures features = PeerLikeFeatures(f.net->options().features(), slots);
  NetworkDenoiser denoiser(f.net);
  DpmSolverSampler sampler;
  SampleRequest request;
  request.num_poses = f.net->options().features().num_poses();
  SampleResult result;
  for (auto _ : state) {
    denoiser.Condition(features);
    sampler.Sample(denoiser, request, nullptr, &result);
  }
  const double flops = PlanFlops(f.net->options(), slots, 1, result.network_evaluations);
  state.counters["mflop_per_plan"] = flops * 1e-6;
  state.counters["gflop_per_s"] =
      benchmark::Counter(flops * 1e-9 * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["parameters_m"] = f.net->NumParameters() * 1e-6;
  PackedLinearImpl::SetEnabled(true);
}
BENCHMARK(BM_PlanFromPeerInputs)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// OpenBLAS single-thread SGEMM rate at n x n x n (through LibTorch's mm): the ceiling.
void BM_SgemmRate(benchmark::State& state) {
  torch::set_num_threads(1);
  const int64_t n = state.range(0);
  const torch::Tensor a = torch::rand({n, n}), b = torch::rand({n, n});
  torch::Tensor c = torch::empty({n, n});
  for (auto _ : state) torch::mm_out(c, a, b);
  state.counters["gflop_per_s"] =
      benchmark::Counter(2.0 * n * n * n * 1e-9 * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SgemmRate)->Arg(128)->Arg(512)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace g2dp

BENCHMARK_MAIN();
