// Several threads, each building, using and destroying its own ipopt refiner: what the experiment
// runner's workers do, one refiner per job. Debian's Ipopt 3.11 drives sequential MUMPS, which is
// not thread-safe; its instances are freed when the IpoptApplication is, so construction and
// destruction are serialised with the solves. (A `main_table` run died of "double free or
// corruption" after about 100 `ipopt` jobs on two workers while they were not; that race is the
// likely cause, but this test did not reproduce the crash without the lock.)
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "refine/ipopt_refiner.h"
#include "tests/refine/refine_test_util.h"

namespace g2dp {
namespace {

TEST(IpoptThreadsTest, RefinersMadeAndDroppedInParallelSolveAlike) {
  auto scene = testing::MakeStraightScene(8.0);
  testing::AddStaticObstacle(scene.get(), 15.0, 0.4);
  IpoptRefinerOptions options;
  options.max_time_ms = 20000.0;
  const RefineResult alone = IpoptRefiner(options).Refine(testing::RequestOf(*scene));
  ASSERT_TRUE(alone.summary.ok()) << alone.summary.BriefReport();
  constexpr int kThreads = 4, kRounds = 60;
  std::vector<int> differing(kThreads, 0);
  std::vector<std::thread> pool;
  for (int t = 0; t < kThreads; ++t) {
    pool.emplace_back([&, t] {
      for (int round = 0; round < kRounds; ++round) {
        IpoptRefiner refiner(options);  // built and destroyed while the others solve
        const RefineResult result = refiner.Refine(testing::RequestOf(*scene));
        const double dx = result.trajectory.poses.back().x - alone.trajectory.poses.back().x;
        const double dy = result.trajectory.poses.back().y - alone.trajectory.poses.back().y;
        if (!result.summary.ok() || dx * dx + dy * dy > 1e-18) ++differing[t];
      }
    });
  }
  for (std::thread& thread : pool) thread.join();
  for (int t = 0; t < kThreads; ++t) EXPECT_EQ(differing[t], 0) << "thread " << t;
}

}  // namespace
}  // namespace g2dp
