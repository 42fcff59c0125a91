// Per-call cost of the refiners on 31-pose horizons (issue 8 targets: ipopt <= 20 ms,
// nlopt <= 20 ms, pdm <= 30 ms median), on two scenes: a clean straight sample (nothing to fix)
// and the same sample driving through a static obstacle. Counters record the solver comparison:
// objective reached, constraint violation, and the fraction of calls that came back refined.
//
// The pdm scene adds a straight lane under the ego (its centreline and drivable area).
//
//   build-<name>/bench/refine_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>

#include "refine/clearance.h"
#include "refine/refiner.h"

namespace g2dp {
namespace {

struct BenchScene {
  Map map;
  Route route;
  VehicleParameters vehicle;
  PlannerInput input;
  Trajectory sample;
};

// A straight 4 m lane along the ego heading (for pdm's centreline proposals and map metrics).
void AddRoad(BenchScene* scene) {
  Lane lane;
  lane.id = 1;
  lane.width = 4.0;
  lane.speed_limit = 10.0;
  lane.roadblock_id = 10;
  std::vector<Vec2> center, left, right;
  for (int i = -2; i <= 30; ++i) {
    center.push_back(ToGlobal(scene->input.ego.pose, Vec2(10.0 * i, 0.0)));
    left.push_back(ToGlobal(scene->input.ego.pose, Vec2(10.0 * i, 2.0)));
    right.push_back(ToGlobal(scene->input.ego.pose, Vec2(10.0 * i, -2.0)));
  }
  lane.centerline = Polyline(center);
  lane.left_boundary = left;
  lane.right_boundary = right;
  scene->map.lanes.push_back(lane);
  scene->map.drivable_area.push_back(scene->map.lanes[0].AsPolygon());
  scene->map.BuildIndex();
  scene->route.lane_ids = {1};
  scene->input.map = &scene->map;
  scene->input.route = &scene->route;
}

std::unique_ptr<BenchScene> MakeScene(bool obstacle) {
  auto scene = std::make_unique<BenchScene>();
  const double speed = 8.0, dt = 0.1;
  scene->input.ego.pose = Pose2{100.0, 50.0, 0.3};
  scene->input.ego.vx = speed;
  scene->input.vehicle = &scene->vehicle;
  scene->sample.dt = dt;
  for (int k = 0; k < 31; ++k) {
    scene->sample.poses.push_back(AdvanceAlongHeading(scene->input.ego.pose, speed * dt * k));
  }
  if (obstacle) {
    ObservedAgent agent;
    agent.id = 1;
    agent.type = AgentType::kStaticObject;
    agent.length = 4.5;
    agent.width = 2.0;
    const Vec2 c = ToGlobal(scene->input.ego.pose, Vec2(15.0, 0.4));
    AgentState state;
    state.x = c.x();
    state.y = c.y();
    state.heading = 0.3;
    state.valid = true;
    agent.history = {state};
    scene->input.agents.push_back(agent);
  }
  AddRoad(scene.get());
  return scene;
}

void RunRefiner(benchmark::State& state, const std::string& yaml, bool obstacle) {
  const RefinerRegistry registry = MakeRefinerRegistry();
  std::unique_ptr<Refiner> refiner = CreateRefiner(registry, ConfigNode::FromString(yaml));
  auto scene = MakeScene(obstacle);
  RefineRequest request;
  request.sample = &scene->sample;
  request.input = &scene->input;
  double objective = 0.0, violation = 0.0, refined = 0.0, time_ms = 0.0, iterations = 0.0;
  int calls = 0;
  for (auto _ : state) {
    RefineResult result = refiner->Refine(request);
    benchmark::DoNotOptimize(result.trajectory.poses.data());
    objective += result.summary.objective_after;
    violation = std::max(violation, result.summary.constraint_violation);
    refined += result.summary.returned_input ? 0.0 : 1.0;
    time_ms += result.summary.time_ms;
    iterations += result.summary.iterations;
    ++calls;
  }
  state.counters["objective"] = objective / std::max(calls, 1);
  state.counters["max_violation"] = violation;
  state.counters["refined_fraction"] = refined / std::max(calls, 1);
  state.counters["summary_ms"] = time_ms / std::max(calls, 1);
  state.counters["iterations"] = iterations / std::max(calls, 1);
}

// Budgets are lifted (1 s of thread CPU time, so a loaded machine does not cut solves short) so
// that the figures measure the solve, not the budget. Quote the CPU column on a loaded machine.
constexpr const char* kIpopt = "type: ipopt\nipopt: {max_time_ms: 1000, budget_clock: thread_cpu}";
constexpr const char* kNloptSlsqp =
    "type: nlopt\nnlopt: {max_time_ms: 1000, budget_clock: thread_cpu}";
constexpr const char* kPdm = "type: pdm";
constexpr const char* kNloptPenalty =
    "type: nlopt\nnlopt: {algorithm: lbfgs_penalty, max_time_ms: 1000, budget_clock: thread_cpu}";

// Ipopt's default MUMPS workspace (1000 %), the setting before mumps_mem_percent was exposed.
constexpr const char* kIpoptMumps1000 =
    "type: ipopt\nipopt: {max_time_ms: 1000, budget_clock: thread_cpu, mumps_mem_percent: 1000}";

void BM_IpoptClean(benchmark::State& s) { RunRefiner(s, kIpopt, false); }
void BM_IpoptObstacle(benchmark::State& s) { RunRefiner(s, kIpopt, true); }
void BM_IpoptCleanMumps1000(benchmark::State& s) { RunRefiner(s, kIpoptMumps1000, false); }
void BM_IpoptObstacleMumps1000(benchmark::State& s) { RunRefiner(s, kIpoptMumps1000, true); }
void BM_NloptSlsqpClean(benchmark::State& s) { RunRefiner(s, kNloptSlsqp, false); }
void BM_NloptSlsqpObstacle(benchmark::State& s) { RunRefiner(s, kNloptSlsqp, true); }
void BM_NloptPenaltyClean(benchmark::State& s) { RunRefiner(s, kNloptPenalty, false); }
void BM_NloptPenaltyObstacle(benchmark::State& s) { RunRefiner(s, kNloptPenalty, true); }

// Any refiner config, from the environment (for trying options without rebuilding):
//   G2DP_REFINER='{type: ipopt, ipopt: {tol: 1e-3}}' refine_bench --benchmark_filter=Custom
std::string CustomRefiner() {
  const char* yaml = std::getenv("G2DP_REFINER");
  return yaml ? yaml : kIpopt;
}
void BM_CustomClean(benchmark::State& s) { RunRefiner(s, CustomRefiner(), false); }
void BM_CustomObstacle(benchmark::State& s) { RunRefiner(s, CustomRefiner(), true); }

void BM_PdmClean(benchmark::State& s) { RunRefiner(s, kPdm, false); }
void BM_PdmObstacle(benchmark::State& s) { RunRefiner(s, kPdm, true); }

BENCHMARK(BM_PdmClean)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PdmObstacle)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IpoptClean)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IpoptObstacle)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IpoptCleanMumps1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IpoptObstacleMumps1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NloptSlsqpClean)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NloptSlsqpObstacle)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NloptPenaltyClean)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NloptPenaltyObstacle)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CustomClean)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CustomObstacle)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace g2dp

BENCHMARK_MAIN();
