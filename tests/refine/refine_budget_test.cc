// The NLP refiners' shared time budget: clock names, wall vs thread-CPU time, and both solvers
// stopping on a budget that expires during the solve.
#include <gtest/gtest.h>

#include <chrono>
#include <stdexcept>
#include <thread>

#include "refine/ipopt_refiner.h"
#include "refine/nlopt_refiner.h"
#include "refine/nlp_refine.h"
#include "tests/refine/refine_test_util.h"

namespace g2dp {
namespace {

using testing::AddStaticObstacle;
using testing::MakeStraightScene;
using testing::RequestOf;

TEST(BudgetClockTest, NamesRoundTripAndBadNamesThrow) {
  for (BudgetClock clock : {BudgetClock::kNone, BudgetClock::kWall, BudgetClock::kThreadCpu}) {
    EXPECT_EQ(StringToBudgetClock(BudgetClockToString(clock)), clock);
  }
  EXPECT_THROW(StringToBudgetClock("cpu"), std::invalid_argument);
  IpoptRefinerOptions ipopt;
  ipopt.budget_clock = "cpu";
  std::string error;
  EXPECT_FALSE(ipopt.IsValid(&error));
  EXPECT_NE(error.find("budget_clock"), std::string::npos) << error;
  NloptRefinerOptions nlopt;
  nlopt.budget_clock = "walltime";
  EXPECT_FALSE(nlopt.IsValid(&error));
}

TEST(RefineBudgetTest, SleepingSpendsWallTimeButNoThreadCpuTime) {
  const RefineBudget wall(BudgetClock::kWall, 20.0);
  const RefineBudget cpu(BudgetClock::kThreadCpu, 20.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(40));
  EXPECT_TRUE(wall.Expired());
  EXPECT_GE(wall.ElapsedMs(), 40.0);
  EXPECT_FALSE(cpu.Expired());
  EXPECT_LT(cpu.ElapsedMs(), 20.0);
  // Busy work spends thread CPU time.
  volatile double sink = 0.0;
  while (!cpu.Expired()) {
    for (int i = 0; i < 10000; ++i) sink = sink + 1e-9 * i;
  }
  EXPECT_GE(cpu.ElapsedMs(), 20.0);
  EXPECT_LE(cpu.RemainingMs(), 0.0);
}

// A budget far below one solve: both solvers stop on it and say so (a budget status with the best
// feasible point, or the input when none was feasible yet), never an unbounded solve.
TEST(RefineBudgetTest, BothSolversStopOnAThreadCpuBudget) {
  auto scene = MakeStraightScene(8.0);
  AddStaticObstacle(scene.get(), 15.0, 0.4);
  IpoptRefinerOptions ipopt;
  ipopt.budget_clock = "thread_cpu";
  ipopt.max_time_ms = 0.05;
  NloptRefinerOptions nlopt;
  nlopt.budget_clock = "thread_cpu";
  nlopt.max_time_ms = 0.05;
  nlopt.max_eval = 100000;
  IpoptRefiner ipopt_refiner(ipopt);
  NloptRefiner nlopt_refiner(nlopt);
  for (Refiner* refiner :
       {static_cast<Refiner*>(&ipopt_refiner), static_cast<Refiner*>(&nlopt_refiner)}) {
    const RefineResult result = refiner->Refine(RequestOf(*scene));
    const RefineStatus status = result.summary.status;
    EXPECT_TRUE(status == RefineStatus::kBudgetExceeded || status == RefineStatus::kFailed)
        << result.summary.BriefReport();
    EXPECT_LT(result.summary.time_ms, 50.0) << result.summary.BriefReport();
    if (status == RefineStatus::kFailed) {
      EXPECT_TRUE(result.summary.returned_input);
    }
  }
}

}  // namespace
}  // namespace g2dp
