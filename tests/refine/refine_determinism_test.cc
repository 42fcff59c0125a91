// Machine-independent refinement: with the default budget (budget_clock none: max_iter alone) the
// same closed-loop `ipopt` rows come out of a run alone and a run beside CPU-bound threads, and a
// time budget that would stop the solver at once changes nothing. The summary names the budget.
#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "evaluation/baseline_planners.h"
#include "evaluation/simulator.h"
#include "refine/ipopt_refiner.h"
#include "scenarios/scenario_generator.h"
#include "scenarios/suites.h"
#include "tests/refine/refine_test_util.h"

namespace g2dp {
namespace {

// IDM's plan refined by Ipopt: what `g2dp simulate --planner idm --refiner ipopt` runs, without
// the experiments layer.
class IpoptRefinedIdm : public Planner {
 public:
  explicit IpoptRefinedIdm(const IpoptRefinerOptions& options) : refiner_(options) {}
  std::string_view name() const override { return "idm+ipopt"; }
  void Reset(const Scenario& scenario) override { idm_.Reset(scenario); }
  Trajectory Plan(const PlannerInput& input, PlannerReport* report) override {
    const Trajectory sample = idm_.Plan(input, report);
    RefineRequest request;
    request.sample = &sample;
    request.input = &input;
    const RefineResult result = refiner_.Refine(request);
    summaries_.push_back(result.summary);
    return result.trajectory;
  }
  const std::vector<RefineSummary>& summaries() const { return summaries_; }

 private:
  IdmPlanner idm_;
  IpoptRefiner refiner_;
  std::vector<RefineSummary> summaries_;
};

// One result row: the scores and the whole simulated ego history.
struct Row {
  MetricScores scores;
  std::vector<EgoState> ego;
};

const std::vector<Scenario>& FewScenarios() {
  static const std::vector<Scenario> scenarios = [] {
    const SuiteSpec val = BuiltinSuite("val");
    std::vector<Scenario> out;
    for (const char* type : {"starting_left_turn", "following_lane_with_lead"}) {
      out.push_back(
          GenerateScenario(val.generator, type, std::string("det_") + type, val.seed).scenario);
    }
    return out;
  }();
  return scenarios;
}

std::vector<Row> RunRows(const IpoptRefinerOptions& options) {
  SimulatorOptions sim;
  sim.duration = 3.0;  // 30 refined planning calls per scenario
  const Simulator simulator(sim);
  std::vector<Row> rows;
  for (const Scenario& scenario : FewScenarios()) {
    IpoptRefinedIdm planner(options);
    const SimulationResult r =
        simulator.RunAndEvaluate(scenario, planner, SimulationMode::kNonReactive);
    Row row{r.scores, {}};
    for (const SimulationStep& step : r.log.steps) row.ego.push_back(step.ego);
    rows.push_back(row);
  }
  return rows;
}

void ExpectSameRows(const std::vector<Row>& a, const std::vector<Row>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].scores.score, b[i].scores.score) << i;
    EXPECT_EQ(a[i].scores.progress_along_route, b[i].scores.progress_along_route) << i;
    EXPECT_EQ(a[i].scores.min_ttc, b[i].scores.min_ttc) << i;
    ASSERT_EQ(a[i].ego.size(), b[i].ego.size()) << i;
    for (size_t k = 0; k < a[i].ego.size(); ++k) {
      EXPECT_EQ(a[i].ego[k].pose.x, b[i].ego[k].pose.x) << i << " step " << k;
      EXPECT_EQ(a[i].ego[k].pose.y, b[i].ego[k].pose.y) << i << " step " << k;
      EXPECT_EQ(a[i].ego[k].pose.heading, b[i].ego[k].pose.heading) << i << " step " << k;
      EXPECT_EQ(a[i].ego[k].vx, b[i].ego[k].vx) << i << " step " << k;
    }
  }
}

// CPU-bound threads (one more than the cores) while alive.
class CpuLoad {
 public:
  CpuLoad() {
    const unsigned n = std::max(2u, std::thread::hardware_concurrency() + 1);
    for (unsigned i = 0; i < n; ++i) {
      threads_.emplace_back([this] {
        volatile double sink = 0.0;
        while (!stop_) {
          for (int k = 0; k < 100000; ++k) sink = sink + 1e-9 * k;
        }
      });
    }
  }
  ~CpuLoad() {
    stop_ = true;
    for (std::thread& t : threads_) t.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::vector<std::thread> threads_;
};

TEST(RefineDeterminismTest, DefaultBudgetIsTheIterationCount) {
  const IpoptRefinerOptions options;
  EXPECT_EQ(options.budget_clock, "none");
  auto scene = testing::MakeStraightScene(8.0);
  testing::AddStaticObstacle(scene.get(), 15.0, 0.4);
  IpoptRefiner refiner(options);
  const RefineResult result = refiner.Refine(testing::RequestOf(*scene));
  EXPECT_EQ(result.summary.budget, "max_iter 100");
  EXPECT_NE(result.summary.BriefReport().find("budget max_iter 100"), std::string::npos);
  IpoptRefinerOptions timed = options;
  timed.budget_clock = "thread_cpu";
  IpoptRefiner timed_refiner(timed);
  EXPECT_EQ(timed_refiner.Refine(testing::RequestOf(*scene)).summary.budget,
            "max_iter 100 or 50 ms thread_cpu");
}

TEST(RefineDeterminismTest, TimeBudgetIsIgnoredWithoutAClock) {
  // 1 microsecond would stop every solve at its first iteration on any clock (the budget test);
  // with budget_clock none the solves run to convergence as with a generous budget.
  IpoptRefinerOptions tiny;
  tiny.max_time_ms = 1e-3;
  IpoptRefinerOptions generous;
  generous.max_time_ms = 1e6;
  ExpectSameRows(RunRows(tiny), RunRows(generous));
}

TEST(RefineDeterminismTest, SameRowsAloneAndBesideACpuBoundJob) {
  const IpoptRefinerOptions options;  // the benchmark default: budget_clock none
  const std::vector<Row> alone = RunRows(options);
  std::vector<Row> loaded;
  {
    const CpuLoad load;
    loaded = RunRows(options);
  }
  ExpectSameRows(alone, loaded);
}

}  // namespace
}  // namespace g2dp
