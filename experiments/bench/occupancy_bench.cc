// Occupancy-layer timings: cost-volume build from the constant-velocity predictor (also with a
// safety margin), its parts, the BEV rasterizer and the U-Net forward pass, at the default grid
// (200 x 200 at 0.5 m) and the paper's (400 x 400 at 0.25 m). The scene: a four-way crossing of two
// 4-lane roads (lanes every 5 m of centreline points, 3.5 m wide), 24 moving vehicles and 6
// pedestrians within the grid. BM_LoggedFramePart times each part of a predicting grid call (the
// shipped U-Net checkpoint's grid) on logged frames of a recorded scenario, as in closed loop (run
// from the repository root; G2DP_BENCH_SCENARIO names another scenario file).
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <random>

#include "core/blas_threads.h"
#include "occupancy/bev_rasterizer.h"
#include "occupancy/constant_velocity_predictor.h"
#include "occupancy/cost_volume_builder.h"
#include "occupancy/log_input.h"
#include "occupancy/occupancy_training.h"
#include "occupancy/route_progress.h"
#include "occupancy/unet_model.h"
#include "occupancy/unet_predictor.h"
#include "scenarios/scenario_io.h"

namespace g2dp {
namespace {

GridSpec Grid(int paper) {
  GridSpec g;
  if (paper) {
    g.size_x = g.size_y = 400;
    g.resolution = 0.25;
  }
  return g;
}

struct Scene {
  Map map;
  Route route;
  PlannerInput input;
};

Scene& BenchScene() {
  static Scene scene = [] {
    Scene s;
    int id = 1;
    for (int axis = 0; axis < 2; ++axis) {
      for (int k = 0; k < 4; ++k) {
        Lane lane;
        lane.id = id++;
        const double offset = -5.25 + 3.5 * k;
        const bool forward = k >= 2;
        std::vector<Vec2> c, l, r;
        for (int n = 0; n <= 60; ++n) {
          const double t = forward ? -150.0 + 5.0 * n : 150.0 - 5.0 * n;
          const double side = forward ? 1.0 : -1.0;
          auto at = [&](double lateral) {
            return axis == 0 ? Vec2(t, offset + lateral * side) : Vec2(offset - lateral * side, t);
          };
          c.push_back(at(0.0));
          l.push_back(at(1.75));
          r.push_back(at(-1.75));
        }
        lane.centerline = Polyline(c);
        lane.left_boundary = l;
        lane.right_boundary = r;
        s.map.lanes.push_back(lane);
      }
    }
    s.map.crosswalks.push_back({1, {Vec2(-12, -8), Vec2(-9, -8), Vec2(-9, 8), Vec2(-12, 8)}});
    s.map.BuildIndex();
    s.route.lane_ids = {3};
    s.input.map = &s.map;
    s.input.route = &s.route;
    s.input.ego.pose = Pose2{-20.0, -1.75, 0.0};
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-45.0, 45.0);
    for (int a = 0; a < 30; ++a) {
      ObservedAgent agent;
      agent.id = a;
      const bool ped = a >= 24;
      agent.type = ped ? AgentType::kPedestrian : AgentType::kVehicle;
      agent.length = ped ? 0.6 : 4.6;
      agent.width = ped ? 0.6 : 1.9;
      const double heading = (a % 4) * kPi / 2, speed = ped ? 1.3 : 4.0 + a % 7;
      const double x = s.input.ego.pose.x + u(rng), y = u(rng);
      for (int k = 20; k >= 0; --k) {
        const double t = -0.1 * k;
        agent.history.push_back(
            AgentState{x + speed * std::cos(heading) * t, y + speed * std::sin(heading) * t,
                       heading, speed * std::cos(heading), speed * std::sin(heading), true});
      }
      s.input.agents.push_back(agent);
    }
    return s;
  }();
  return scene;
}

void BM_CostVolumeFromConstantVelocity(benchmark::State& state) {
  ConstantVelocityOptions options;
  options.grid.grid = Grid(state.range(0));
  ConstantVelocityPredictor predictor(options);
  CostVolumeBuilder builder(&predictor, CostVolumeOptions{});
  const PlannerInput& input = BenchScene().input;
  for (auto _ : state) benchmark::DoNotOptimize(builder.Build(input).get());
}
BENCHMARK(BM_CostVolumeFromConstantVelocity)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The build with the safety margin (occupancy_margin.h) at 0, 1 and 2 m: its cost per predicting
// call is the difference to margin 0.
void BM_CostVolumeWithMargin(benchmark::State& state) {
  ConstantVelocityOptions options;
  options.grid.grid = Grid(state.range(0));
  ConstantVelocityPredictor predictor(options);
  CostVolumeOptions volume_options;
  volume_options.margin = static_cast<double>(state.range(1));
  CostVolumeBuilder builder(&predictor, volume_options);
  const PlannerInput& input = BenchScene().input;
  for (auto _ : state) benchmark::DoNotOptimize(builder.Build(input).get());
}
BENCHMARK(BM_CostVolumeWithMargin)->ArgsProduct({{0, 1}, {0, 1, 2}})->Unit(benchmark::kMillisecond);

void BM_ConstantVelocityPredict(benchmark::State& state) {
  ConstantVelocityOptions options;
  options.grid.grid = Grid(state.range(0));
  ConstantVelocityPredictor predictor(options);
  std::vector<float> occ;
  for (auto _ : state) {
    predictor.Predict(BenchScene().input, &occ);
    benchmark::DoNotOptimize(occ.data());
  }
}
BENCHMARK(BM_ConstantVelocityPredict)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_RouteProgressMap(benchmark::State& state) {
  RouteProgressMap map(Grid(state.range(0)), RouteProgressOptions{});
  std::vector<float> r;
  for (auto _ : state) {
    map.Compute(BenchScene().input, &r);
    benchmark::DoNotOptimize(r.data());
  }
}
BENCHMARK(BM_RouteProgressMap)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_FuseCostVolume(benchmark::State& state) {
  const GridSpec g = Grid(state.range(0));
  std::vector<float> occ(30 * g.cells(), 0.3f), route(g.cells(), 0.5f);
  CostVolume volume(g, 30, 0.1);
  for (auto _ : state) {
    FuseCostVolumeInto(occ, route, 0.95, &volume);
    benchmark::DoNotOptimize(volume.slice(1));
  }
}
BENCHMARK(BM_FuseCostVolume)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_CostVolumeQuery(benchmark::State& state) {
  const GridSpec g = Grid(0);
  CostVolume volume(g, 30, 0.1);
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int tau = 1; tau <= 30; ++tau) {
    for (int c = 0; c < g.cells(); ++c) volume.slice(tau)[c] = u(rng);
  }
  std::uniform_real_distribution<double> p(-40.0, 40.0), t(1.0, 30.0);
  std::vector<std::array<double, 3>> queries(4096);
  for (auto& q : queries) q = {t(rng), p(rng), p(rng)};
  size_t k = 0;
  for (auto _ : state) {
    const auto& q = queries[k++ & 4095];
    benchmark::DoNotOptimize(volume.Query(q[0], q[1], q[2]));
  }
}
BENCHMARK(BM_CostVolumeQuery);

void BM_RasterizeBev(benchmark::State& state) {
  BevRasterOptions options;
  options.grid = Grid(state.range(0));
  BevRasterizer rasterizer(options);
  BevRasters rasters;
  for (auto _ : state) {
    rasterizer.Rasterize(BenchScene().input, &rasters);
    benchmark::DoNotOptimize(rasters.static_map.data());
  }
}
BENCHMARK(BM_RasterizeBev)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// U-Net forward, batch 1, 2 intra-op threads (random weights). Args: paper grid, base channels
// (0 = the default), input skip.
void BM_UNetForward(benchmark::State& state) {
  torch::set_num_threads(2);
  BevRasterOptions raster;
  raster.grid = Grid(state.range(0));
  UNetOptions options;
  if (state.range(1) > 0) options.base_channels = static_cast<int>(state.range(1));
  options.input_skip = state.range(2) != 0;
  UNet net(UNetInputChannels(raster), 30, options);
  net->eval();
  torch::InferenceMode guard;
  const torch::Tensor x =
      torch::rand({1, UNetInputChannels(raster), raster.grid.size_y, raster.grid.size_x});
  for (auto _ : state) {
    const torch::Tensor o = torch::sigmoid(net->forward(x));
    benchmark::DoNotOptimize(o.data_ptr<float>());
  }
}
BENCHMARK(BM_UNetForward)
    ->Args({0, 0, 1})
    ->Args({1, 0, 1})
    ->Args({0, 16, 1})
    ->Args({0, 8, 0})
    ->Args({0, 16, 0})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0);

// The cv_prior `unet` predictor per frame at the default grid, batch 1, ONE intra-op thread:
// rasterize + constant_velocity slices + U-Net forward + sigmoid (what UNetPredictor::Predict
// does, random weights). Args: input skip, fused full-resolution stage (occupancy/unet_tail.h;
// 0: LibTorch's operators), sparse stem (occupancy/unet_stem.h; 0: LibTorch's conv).
void BM_UNetCvPriorPredict(benchmark::State& state) {
  torch::set_num_threads(1);
  ApplyDefaultBlasThreads();
  UNetImpl::SetFusedTail(state.range(1) != 0);
  UNetImpl::SetSparseStem(state.range(2) != 0);
  BevRasterOptions raster;
  BevRasterizer rasterizer(raster);
  BevRasters rasters;
  ConstantVelocityOptions cv_options;
  ConstantVelocityPredictor cv(cv_options);
  UNetOptions options;
  options.input_skip = state.range(0) != 0;
  options.cv_prior = true;
  const int planes = UNetInputChannels(raster, options, 30);
  UNet net(planes, 30, options);
  net->eval();
  const GridSpec& g = raster.grid;
  std::vector<float> input(static_cast<size_t>(planes) * g.cells()),
      occupancy(static_cast<size_t>(30) * g.cells());
  for (auto _ : state) {
    rasterizer.Rasterize(BenchScene().input, &rasters);
    RastersToInput(rasters, input.data());
    cv.PredictInto(BenchScene().input,
                   input.data() + static_cast<size_t>(UNetInputChannels(raster)) * g.cells());
    net->Probabilities(torch::from_blob(input.data(), {1, planes, g.size_y, g.size_x}),
                       occupancy.data());
    benchmark::DoNotOptimize(occupancy.data());
  }
  UNetImpl::SetFusedTail(true);
  UNetImpl::SetSparseStem(true);
}
BENCHMARK(BM_UNetCvPriorPredict)
    ->Args({1, 1, 1})
    ->Args({1, 1, 0})
    ->Args({1, 0, 0})
    ->Args({0, 1, 1})
    ->Args({0, 0, 0})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0);

// One part of a predicting grid call on 10 consecutive logged frames (cycled) of a recorded
// scenario, at the shipped U-Net's grid (200 x 200 at 0.5 m, 30 slices), one LibTorch thread.
// Arg: 0 BEV rasters, 1 constant-velocity slices, 2 route-progress map, 3 the U-Net predictor
// (rasters, p_cv slices, network: UNetPredictor::Predict), 4 the whole cost volume (predictor,
// route map, fusion: CostVolumeBuilder::Build with refresh_calls 1), computed at once (a deferred
// volume costs what its readers read: guided_planning_bench's BM_GridEndToEnd times that).
void BM_LoggedFramePart(benchmark::State& state) {
  torch::set_num_threads(1);
  ApplyDefaultBlasThreads();  // one BLAS thread, as in closed loop (OPENBLAS_NUM_THREADS wins)
  static const Scenario scenario = [] {
    const char* file = std::getenv("G2DP_BENCH_SCENARIO");
    return ReadScenario(
        file != nullptr ? file : "data/suites/val/val_near_multiple_vehicles_0000.json.gz");
  }();
  std::vector<PlannerInput> frames;
  for (int k = 0; k < 10; ++k) {
    frames.push_back(LogPlannerInput(scenario, scenario.start_frame() + 20 + k));
  }
  const UNetPredictorOptions unet_options;
  std::unique_ptr<OccupancyPredictor> unet = MakeUNetPredictor(unet_options);
  const OccupancyModelConfig model =
      ReadOptions<OccupancyTrainConfig>(
          ConfigNode::FromFile(unet_options.checkpoint + "/config.yaml"))
          .model;
  BevRasterizer rasterizer(model.raster);
  BevRasters rasters;
  ConstantVelocityPredictor cv(CvPriorOptions(model));
  RouteProgressMap route(model.raster.grid, RouteProgressOptions{});
  CostVolumeOptions volume_options;
  volume_options.refresh_calls = 1;
  volume_options.deferred = false;
  CostVolumeBuilder builder(unet.get(), volume_options);
  std::vector<float> out;
  size_t k = 0;
  for (auto _ : state) {
    const PlannerInput& input = frames[k++ % frames.size()];
    switch (state.range(0)) {
      case 0:
        rasterizer.Rasterize(input, &rasters);
        break;
      case 1:
        cv.Predict(input, &out);
        break;
      case 2:
        route.Compute(input, &out);
        break;
      case 3:
        unet->Predict(input, &out);
        break;
      default:
        benchmark::DoNotOptimize(builder.Build(input).get());
    }
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_LoggedFramePart)->DenseRange(0, 4)->Unit(benchmark::kMillisecond)->MinTime(1.0);

}  // namespace
}  // namespace g2dp

BENCHMARK_MAIN();
