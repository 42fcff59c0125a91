// Guidance benchmarks: grid energy value + gradient for a 31-pose trajectory (goal <= 50 us),
// against its plain point-by-point evaluation (grid_energy_reference.h, GridEnergy's first
// implementation: the before / after ratio of one run), the sparse collision energy, and the
// overhead of WeightedSum and of the sampler hook's normalised-state conversion around one grid
// term, and the drivable-area energy's point-in-lane test, plain against indexed (IndexedPolygon).
// Torch-free; the planning-call cost of guidance is guided_planning_bench.cc.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "core/geometry.h"
#include "guidance/energy_registry.h"
#include "guidance/guidance_strategy.h"
#include "guidance/terms/grid_energy.h"
#include "guidance/terms/sparse_energy.h"
#include "occupancy/cost_volume.h"
#include "tests/guidance/grid_energy_reference.h"

namespace g2dp {
namespace {

// The paper's volume: 30 slices of 400 x 400 at 0.25 m, a few moving Gaussian blobs.
std::shared_ptr<const CostVolume> PaperVolume() {
  GridSpec spec;
  spec.size_x = spec.size_y = 400;
  spec.resolution = 0.25;
  spec.origin_x = spec.origin_y = -50.0;
  auto volume = std::make_shared<CostVolume>(spec, 30, 0.1);
  for (int tau = 1; tau <= 30; ++tau) {
    float* data = volume->slice(tau);
    for (int j = 0; j < spec.size_y; ++j) {
      for (int i = 0; i < spec.size_x; ++i) {
        const double x = spec.CellCenterX(i), y = spec.CellCenterY(j);
        const double bx = 12.0 + 0.3 * tau, by = -0.8;
        data[j * spec.size_x + i] =
            static_cast<float>(0.05 * std::abs(y) / 10.0 +
                               std::exp(-((x - bx) * (x - bx) + (y - by) * (y - by)) / 4.0));
      }
    }
  }
  return volume;
}

Trajectory Path(int poses = 31) {
  Trajectory traj;
  traj.dt = 0.1;
  for (int k = 0; k < poses; ++k) {
    const double t = k * traj.dt;
    traj.poses.push_back(Pose2{6.0 * t, 0.2 * t * t, 0.13 * t});
  }
  return traj;
}

EnergyContext Context() {
  EnergyContext ctx;
  ctx.cost_volume = PaperVolume();
  std::vector<NeighbourFuture> futures;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> pos(-30.0, 30.0), vel(-8.0, 8.0);
  for (int n = 0; n < 32; ++n) {
    NeighbourFuture f;
    const double x = pos(rng), y = pos(rng) / 3.0, vx = vel(rng);
    for (int tau = 0; tau <= 30; ++tau) {
      OrientedBox box;
      box.center = Vec2(x + vx * 0.1 * tau, y);
      box.length = 4.5;
      box.width = 1.9;
      f.boxes.push_back(box);
      f.valid.push_back(true);
    }
    futures.push_back(f);
  }
  ctx.predicted_futures = std::make_shared<const std::vector<NeighbourFuture>>(futures);
  ctx.oracle_futures = ctx.predicted_futures;
  return ctx;
}

void BM_GridEnergyValueAndGradient(benchmark::State& state) {
  const EnergyContext ctx = Context();
  GridEnergy::Options options;
  options.aggregation = state.range(0) == 0 ? "topk" : (state.range(0) == 1 ? "mean" : "max");
  GridEnergy energy(ctx.cost_volume, ctx.vehicle, options);
  const Trajectory x = Path();
  TrajectoryGradient grad;
  double value = 0.0;
  for (auto _ : state) {
    energy.Evaluate(x, &value, &grad);
    benchmark::DoNotOptimize(value);
    benchmark::DoNotOptimize(grad.data());
  }
  state.SetLabel(options.aggregation + ", " + std::to_string(energy.lattice().size()) + " points");
}
BENCHMARK(BM_GridEnergyValueAndGradient)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// The same value + gradient through grid_energy_reference.h (one CostVolume::Query per point).
void BM_GridEnergyReference(benchmark::State& state) {
  const EnergyContext ctx = Context();
  GridEnergy::Options options;
  options.aggregation = state.range(0) == 0 ? "topk" : (state.range(0) == 1 ? "mean" : "max");
  const GridEnergy energy(ctx.cost_volume, ctx.vehicle, options);
  const Trajectory x = Path();
  TrajectoryGradient grad;
  double value = 0.0;
  for (auto _ : state) {
    EvaluateGridEnergyReference(*ctx.cost_volume, energy.lattice(), energy.aggregation(),
                                energy.selected_points(), x, &value, &grad);
    benchmark::DoNotOptimize(value);
    benchmark::DoNotOptimize(grad.data());
  }
  state.SetLabel(options.aggregation + ", " + std::to_string(energy.lattice().size()) + " points");
}
BENCHMARK(BM_GridEnergyReference)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_GridEnergyValueOnly(benchmark::State& state) {
  const EnergyContext ctx = Context();
  GridEnergy energy(ctx.cost_volume, ctx.vehicle, GridEnergy::Options{});
  const Trajectory x = Path();
  double value = 0.0;
  for (auto _ : state) {
    energy.Evaluate(x, &value, nullptr);
    benchmark::DoNotOptimize(value);
  }
}
BENCHMARK(BM_GridEnergyValueOnly)->Unit(benchmark::kMicrosecond);

void BM_SparseEnergy(benchmark::State& state) {
  EnergyContext ctx = Context();
  auto all = *ctx.predicted_futures;
  all.resize(state.range(0));
  ctx.predicted_futures = std::make_shared<const std::vector<NeighbourFuture>>(all);
  SparseCollisionEnergy energy(ctx, SparseCollisionEnergy::Options{});
  const Trajectory x = Path();
  TrajectoryGradient grad;
  double value = 0.0;
  for (auto _ : state) {
    energy.Evaluate(x, &value, &grad);
    benchmark::DoNotOptimize(value);
  }
  state.SetLabel(std::to_string(state.range(0)) + " neighbours");
}
BENCHMARK(BM_SparseEnergy)->Arg(10)->Arg(32)->Unit(benchmark::kMicrosecond);

// One grid term inside a WeightedSum (the strategies' composition).
void BM_WeightedSumOfGrid(benchmark::State& state) {
  const EnergyContext ctx = Context();
  WeightedSum sum;
  sum.Add(std::make_unique<GridEnergy>(ctx.cost_volume, ctx.vehicle, GridEnergy::Options{}), 1.0);
  const Trajectory x = Path();
  TrajectoryGradient grad;
  double value = 0.0;
  for (auto _ : state) {
    sum.Evaluate(x, &value, &grad);
    benchmark::DoNotOptimize(value);
  }
}
BENCHMARK(BM_WeightedSumOfGrid)->Unit(benchmark::kMicrosecond);

// The grid strategy's hook: normalised rows -> metres, WeightedSum, gradient back.
void BM_GridHookEnergyGradient(benchmark::State& state) {
  const EnergyContext ctx = Context();
  EnergyRegistry energies("energy term");
  RegisterBuiltinEnergies(energies);
  GuidanceRegistry strategies("guidance strategy");
  RegisterBuiltinStrategies(strategies);
  const ConfigNode node =
      ConfigNode::FromString("strategy: weighted_sum\nterms:\n  - {name: grid, weight: 1.0}\n");
  auto hook = ReadGuidance(node, strategies, energies)->Build(ctx);
  const Trajectory x = Path();
  std::vector<double> rows;
  for (const Pose2& p : x.poses) {
    rows.insert(rows.end(),
                {(p.x - 10.0) / 20.0, p.y / 20.0, std::cos(p.heading), std::sin(p.heading)});
  }
  std::vector<double> grad(rows.size()), energies_out(1);
  SamplerStep st;
  st.step = 7;
  st.num_poses = x.size();
  for (auto _ : state) {
    hook->EnergyGradient(st, rows.data(), grad.data(), energies_out.data());
    benchmark::DoNotOptimize(grad.data());
  }
}
BENCHMARK(BM_GridHookEnergyGradient)->Unit(benchmark::kMicrosecond);

// The drivable-area energy's inner test: is a footprint corner in a lane strip of 162 vertices
// (80 m, curving, as the procedural lanes are)? Arg 0: Contains(polygon, p); 1: IndexedPolygon.
void BM_PointInLaneStrip(benchmark::State& state) {
  Polygon strip;
  for (int i = 0; i <= 80; ++i) strip.emplace_back(i, 0.01 * i * i + 1.75);
  for (int i = 80; i >= 0; --i) strip.emplace_back(i, 0.01 * i * i - 1.75);
  const IndexedPolygon indexed(strip);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(0.0, 80.0), lateral(-2.5, 2.5);
  std::vector<Vec2> points;
  for (int k = 0; k < 1024; ++k) {
    const double px = x(rng);
    points.emplace_back(px, 0.01 * px * px + lateral(rng));
  }
  for (auto _ : state) {
    int inside = 0;
    for (const Vec2& p : points)
      inside += state.range(0) ? indexed.Contains(p) : Contains(strip, p);
    benchmark::DoNotOptimize(inside);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(points.size()));
}
BENCHMARK(BM_PointInLaneStrip)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace g2dp

BENCHMARK_MAIN();
