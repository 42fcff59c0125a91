// The guidance cost of one planning call (goal: grid-guided <= 1.10x unguided): the
// diffusion planner with a randomly initialised denoiser of the shipped size
// (experiments/configs/denoiser.yaml's model section, one LibTorch thread) on a val scenario,
// unguided vs grid vs sparse guided as configured in experiments/configs/guidance, the cost volume
// given (oracle occupancy on the default 200 x 200 x 30 grid at 0.5 m, built once) and the energy
// context (what the strategy's terms need) and hook built per call as the guided planner builds
// them: the guidance file parsed once into a GuidanceBuilder, no YAML on the planning path.
// BM_GuidanceCostRatio runs all modes interleaved per iteration and reports median thread-CPU times
// and their ratios. BM_GridEndToEnd times the grid-guided call with its cost volume built per call
// as in closed loop (U-Net prediction, route map, fusion; cost_volume.refresh_calls the Arg) over
// consecutive logged frames, with the U-Net's fused stage on and off. Run from the repository root
// (configs and data/suites/val are read relative to it; G2DP_BENCH_SCENARIO names another scenario
// file, G2DP_BENCH_MODEL another denoiser config, e.g. experiments/configs/denoiser_dp_size.yaml).
#include <benchmark/benchmark.h>
#include <time.h>
#include <torch/torch.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "core/blas_threads.h"
#include "diffusion/diffusion_planner.h"
#include "diffusion/network_denoiser.h"
#include "experiments/assembly/planning_context.h"
#include "guidance/energy_registry.h"
#include "guidance/guidance_strategy.h"
#include "occupancy/cost_volume_builder.h"
#include "occupancy/log_input.h"
#include "occupancy/oracle_predictor.h"
#include "occupancy/unet_model.h"
#include "scenarios/scenario_io.h"

namespace g2dp {
namespace {

const char* const kModes[] = {"unguided", "grid", "sparse_predicted", "sparse_oracle"};

struct PlanFixture {
  Scenario scenario;
  PlannerInput input;
  DenoiserNet net{nullptr};
  std::shared_ptr<const CostVolume> volume;
  // Per kModes entry, the file's guidance section parsed once (as a guided planner does).
  std::vector<std::unique_ptr<GuidanceBuilder>> guidance;

  PlanFixture() {
    torch::set_num_threads(1);
    ApplyDefaultBlasThreads();  // one BLAS thread, as in closed loop (OPENBLAS_NUM_THREADS wins)
    const char* file = std::getenv("G2DP_BENCH_SCENARIO");
    scenario = ReadScenario(
        file != nullptr ? file : "data/suites/val/val_near_multiple_vehicles_0000.json.gz");
    input = LogPlannerInput(scenario, scenario.start_frame() + 20);
    const char* model = std::getenv("G2DP_BENCH_MODEL");
    net = DenoiserNet(ReadOptions<DenoiserNetOptions>(
        ConfigNode::FromFile(model != nullptr ? model : "experiments/configs/denoiser.yaml")
            .Child("model")));
    torch::manual_seed(1);
    torch::NoGradGuard no_grad;
    for (torch::Tensor& p : net->parameters()) p.normal_(0.0, 0.05);  // trained-like, non-zero
    OraclePredictor oracle{OraclePredictorOptions{}};
    CostVolumeBuilder builder(&oracle, CostVolumeOptions{});
    volume = builder.Build(input);
    EnergyRegistry energies{"energy term"};
    RegisterBuiltinEnergies(energies);
    GuidanceRegistry strategies{"guidance strategy"};
    RegisterBuiltinStrategies(strategies);
    for (const char* mode : kModes) {
      guidance.push_back(ReadGuidance(
          ConfigNode::FromFile(std::string("experiments/configs/guidance/") + mode + ".yaml")
              .Child("guidance"),
          strategies, energies));
    }
  }
};

PlanFixture& SharedPlan() {
  static PlanFixture fixture;
  return fixture;
}

// A diffusion planner whose hook is built per call as the guided planner builds it (context from
// the input, the given cost volume, the mode's guidance section).
struct ModePlanner {
  std::unique_ptr<DiffusionPlanner> planner;
  std::unique_ptr<SamplerHook> hook;

  ModePlanner(PlanFixture& f, int mode) {
    planner = std::make_unique<DiffusionPlanner>(DiffusionPlannerOptions{},
                                                 std::make_unique<NetworkDenoiser>(f.net));
    planner->Reset(f.scenario);
    planner->SetHookProvider([this, &f, mode](const PlannerInput& in) {
      hook.reset();
      const GuidanceBuilder& builder = *f.guidance[mode];
      PlannerInput honest = in;
      if (!builder.needs().oracle_futures) honest.scenario = nullptr;
      const EnergyContext ctx =
          MakeEnergyContext(honest, f.volume, 30, 0.1, EnergyContextOptions{}, builder.needs());
      hook = builder.Build(ctx);
      return hook.get();
    });
  }
  Trajectory Plan(const PlannerInput& input) {
    Trajectory plan = planner->Plan(input);
    hook.reset();
    return plan;
  }
};

// The per-call set-up a guided call adds before sampling: the energy context (neighbour futures,
// ego-frame map) and the hook with its terms, for each mode.
void BM_GuidanceSetUp(benchmark::State& state) {
  PlanFixture& f = SharedPlan();
  const int mode = static_cast<int>(state.range(0));
  const GuidanceBuilder& builder = *f.guidance[mode];
  PlannerInput honest = f.input;
  if (!builder.needs().oracle_futures) honest.scenario = nullptr;
  for (auto _ : state) {
    const EnergyContext ctx =
        MakeEnergyContext(honest, f.volume, 30, 0.1, EnergyContextOptions{}, builder.needs());
    benchmark::DoNotOptimize(builder.Build(ctx));
  }
  state.SetLabel(kModes[mode]);
}
BENCHMARK(BM_GuidanceSetUp)->DenseRange(1, 3)->Unit(benchmark::kMicrosecond);

double ThreadCpuMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

void BM_PlanningCall(benchmark::State& state) {
  PlanFixture& f = SharedPlan();
  ModePlanner planner(f, static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(planner.Plan(f.input));
  state.SetLabel(kModes[state.range(0)]);
}
BENCHMARK(BM_PlanningCall)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

// All modes interleaved in every iteration (so machine load affects them alike); counters are
// the median per-call thread CPU time of each mode over the iterations, and their ratios.
void BM_GuidanceCostRatio(benchmark::State& state) {
  PlanFixture& f = SharedPlan();
  constexpr int kCount = sizeof(kModes) / sizeof(kModes[0]);
  std::vector<std::unique_ptr<ModePlanner>> planners;
  for (int m = 0; m < kCount; ++m) planners.push_back(std::make_unique<ModePlanner>(f, m));
  std::vector<std::vector<double>> ms(kCount);
  for (auto _ : state) {
    for (int m = 0; m < kCount; ++m) {
      const double start = ThreadCpuMs();
      benchmark::DoNotOptimize(planners[m]->Plan(f.input));
      ms[m].push_back(ThreadCpuMs() - start);
    }
  }
  std::vector<double> median(kCount);
  for (int m = 0; m < kCount; ++m) {
    std::nth_element(ms[m].begin(), ms[m].begin() + ms[m].size() / 2, ms[m].end());
    median[m] = ms[m][ms[m].size() / 2];
    state.counters[std::string(kModes[m]) + "_ms"] = median[m];
    if (m > 0) state.counters[std::string(kModes[m]) + "_vs_unguided"] = median[m] / median[0];
  }
}
BENCHMARK(BM_GuidanceCostRatio)->Iterations(40)->Unit(benchmark::kMillisecond);

// The grid planner's call end to end: a PlanningContext with the shipped U-Net
// (checkpoints/occupancy_unet, one thread) builds the cost volume of each call, predicting every
// `refresh_calls` (the Arg) calls and reusing the prediction in between; the calls walk 30
// consecutive logged frames (0.1 s apart) of the fixture's scenario, each frame planned by the
// unguided planner and the grid planner in turn. Counters: mean and median thread-CPU ms per call
// of both and their ratios (the mean counts the predicting calls in proportion). Second Arg: 2 the
// shipped path (the U-Net's fused full-resolution stage and sparse stem, occupancy/unet_tail.h,
// unet_stem.h, and the deferred volume, cost_volume.deferred), 1 the same with the volume computed
// at once, 0 LibTorch's operators (at once).
void BM_GridEndToEnd(benchmark::State& state) {
  PlanFixture& f = SharedPlan();
  UNetImpl::SetFusedTail(state.range(1) != 0);
  UNetImpl::SetSparseStem(state.range(1) != 0);
  PlanningContextOptions options;
  options.occupancy = "unet";
  options.occupancy_options["checkpoint"] = "checkpoints/occupancy_unet";
  options.cost_volume.refresh_calls = static_cast<int>(state.range(0));
  options.cost_volume.deferred = state.range(1) == 2;
  PlanningContext context(options, ConfigNode());
  const GuidanceBuilder& builder = *f.guidance[1];  // grid
  context.Require(builder.needs(), "grid guidance");
  DiffusionPlanner grid(DiffusionPlannerOptions{}, std::make_unique<NetworkDenoiser>(f.net));
  std::unique_ptr<SamplerHook> hook;
  grid.SetHookProvider([&](const PlannerInput& in) {
    hook.reset();
    hook = builder.Build(context.For(in));
    return hook.get();
  });
  ModePlanner unguided(f, 0);
  std::vector<PlannerInput> inputs;
  for (int k = 0; k < 30; ++k) inputs.push_back(LogPlannerInput(f.scenario, f.input.frame + k));
  std::vector<double> ms[2];
  for (auto _ : state) {
    grid.Reset(f.scenario);
    context.Reset();
    for (const PlannerInput& input : inputs) {
      double start = ThreadCpuMs();
      benchmark::DoNotOptimize(unguided.Plan(input));
      ms[0].push_back(ThreadCpuMs() - start);
      start = ThreadCpuMs();
      benchmark::DoNotOptimize(grid.Plan(input));
      hook.reset();
      ms[1].push_back(ThreadCpuMs() - start);
    }
  }
  const char* const names[] = {"unguided", "grid"};
  double mean[2], median[2];
  for (int m = 0; m < 2; ++m) {
    mean[m] = 0.0;
    for (double v : ms[m]) mean[m] += v / ms[m].size();
    std::nth_element(ms[m].begin(), ms[m].begin() + ms[m].size() / 2, ms[m].end());
    median[m] = ms[m][ms[m].size() / 2];
    state.counters[std::string(names[m]) + "_mean_ms"] = mean[m];
    state.counters[std::string(names[m]) + "_median_ms"] = median[m];
  }
  state.counters["mean_ratio"] = mean[1] / mean[0];
  state.counters["median_ratio"] = median[1] / median[0];
  state.counters["predictions"] = context.predictions();
  UNetImpl::SetFusedTail(true);
  UNetImpl::SetSparseStem(true);
}
BENCHMARK(BM_GridEndToEnd)
    ->ArgsProduct({{1, 3, 5, 10}, {2, 1, 0}})
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace g2dp

BENCHMARK_MAIN();
