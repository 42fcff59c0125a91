// Cost of the closed-loop evaluation apart from the planner: log replay through the simulator
// (LQR + bicycle, non-reactive and reactive agents) and all metrics (TTC included), per 15 s
// scenario. Goal: <= 30 ms of one core for log replay NR + metrics.
//
// The scene: a three-lane road of 20 chained 30 m lane segments per lane (60 lanes, 20
// roadblocks), 15 vehicles, the expert at 12 m/s changing lanes once. Set G2DP_BENCH_SCENARIO to
// a scenario file to measure that one instead.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "evaluation/baseline_planners.h"
#include "evaluation/simulator.h"
#include "scenarios/scenario_io.h"

namespace g2dp {
namespace {

constexpr double kLaneWidth = 3.5;
constexpr int kSegments = 20;
constexpr double kSegmentLength = 30.0;

Lane Segment(int id, double x0, double y, int roadblock) {
  Lane lane;
  lane.id = id;
  std::vector<Vec2> points;
  for (int k = 0; k <= 15; ++k) points.emplace_back(x0 + kSegmentLength * k / 15.0, y);
  lane.centerline = Polyline(points);
  for (const Vec2& p : points) {
    lane.left_boundary.emplace_back(p.x(), y + 0.5 * kLaneWidth);
    lane.right_boundary.emplace_back(p.x(), y - 0.5 * kLaneWidth);
  }
  lane.speed_limit = 15.0;
  lane.roadblock_id = roadblock;
  return lane;
}

Scenario SyntheticScenario() {
  Scenario s;
  s.id = "bench";
  s.type = "changing_lane";
  s.history_frames = 20;
  s.num_frames = 20 + 151;
  for (int seg = 0; seg < kSegments; ++seg) {
    for (int l = 0; l < 3; ++l) {
      Lane lane = Segment(100 * seg + l, -50.0 + seg * kSegmentLength, l * kLaneWidth, seg);
      if (seg + 1 < kSegments) lane.successors = {100 * (seg + 1) + l};
      if (seg > 0) lane.predecessors = {100 * (seg - 1) + l};
      s.map.lanes.push_back(lane);
    }
  }
  const double x1 = -50.0 + kSegments * kSegmentLength;
  s.map.drivable_area.push_back({{-50.0, -0.5 * kLaneWidth},
                                 {x1, -0.5 * kLaneWidth},
                                 {x1, 2.5 * kLaneWidth},
                                 {-50.0, 2.5 * kLaneWidth}});
  s.map.BuildIndex();
  for (int f = 0; f < s.num_frames; ++f) {
    const double t = s.TimeOf(f);
    EgoState e;
    e.time = t;
    // Lane change from lane 0 to lane 1 between t = 4 s and t = 8 s.
    const double u = std::clamp((t - 4.0) / 4.0, 0.0, 1.0);
    const double y = kLaneWidth * (u - std::sin(2 * kPi * u) / (2 * kPi));
    const double dy_dt =
        (t > 4.0 && t < 8.0) ? kLaneWidth * (1 - std::cos(2 * kPi * u)) / 4.0 : 0.0;
    e.pose = {12.0 * t, y, std::atan2(dy_dt, 12.0)};
    e.vx = 12.0;
    s.expert_log.push_back(e);
  }
  s.ego_initial = s.expert_log[s.start_frame()];
  for (int a = 0; a < 20; ++a) {
    Agent agent;
    agent.id = a;
    const int lane = a % 3;
    const double x0 = -40.0 + 25.0 * (a / 3) + 7.0 * lane;
    const double v = 8.0 + (a % 5);
    for (int f = 0; f < s.num_frames; ++f) {
      AgentState st;
      st.x = x0 + v * s.TimeOf(f);
      st.y = lane * kLaneWidth;
      st.vx = v;
      st.valid = true;
      agent.states.push_back(st);
    }
    if (lane == 0 && x0 < 30.0 && x0 > -10.0) continue;  // keep the ego's start clear
    if (lane == 1 && x0 < 100.0) continue;               // and its lane change
    s.agents.push_back(agent);
  }
  return s;
}

const Scenario& BenchScenario() {
  static const Scenario scenario = [] {
    const char* path = std::getenv("G2DP_BENCH_SCENARIO");
    return path ? ReadScenario(path) : SyntheticScenario();
  }();
  return scenario;
}

void BM_LogReplaySimulation(benchmark::State& state, SimulationMode mode) {
  const Scenario& s = BenchScenario();
  const Simulator simulator;
  for (auto _ : state) {
    LogReplayPlanner planner;
    SimulationLog log = simulator.Run(s, planner, mode);
    benchmark::DoNotOptimize(log.steps.data());
  }
}

void BM_AllMetrics(benchmark::State& state) {
  const Scenario& s = BenchScenario();
  LogReplayPlanner planner;
  const SimulationLog log = Simulator().Run(s, planner, SimulationMode::kNonReactive);
  for (auto _ : state) {
    const MapIndex map(s.map);
    MetricScores scores = EvaluateLog(s, map, log);
    benchmark::DoNotOptimize(scores.score);
  }
}

void BM_LogReplayPlusMetrics(benchmark::State& state) {
  const Scenario& s = BenchScenario();
  const Simulator simulator;
  for (auto _ : state) {
    LogReplayPlanner planner;
    const SimulationResult r = simulator.RunAndEvaluate(s, planner, SimulationMode::kNonReactive);
    benchmark::DoNotOptimize(r.scores.score);
  }
}

BENCHMARK_CAPTURE(BM_LogReplaySimulation, nr, SimulationMode::kNonReactive)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LogReplaySimulation, r, SimulationMode::kReactive)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AllMetrics)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LogReplayPlusMetrics)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace g2dp

BENCHMARK_MAIN();
