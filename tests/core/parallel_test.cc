// ParallelFor: every index runs exactly once for any thread count, progress ends at (n, n).
#include "core/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <vector>

namespace g2dp {
namespace {

TEST(ParallelForTest, EveryIndexRunsExactlyOnce) {
  for (int threads : {0, 1, 3, 8}) {
    std::vector<std::atomic<int>> runs(257);
    ParallelFor(static_cast<int>(runs.size()), threads, [&](int i) { ++runs[i]; });
    for (size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(runs[i].load(), 1) << threads << " " << i;
  }
}

TEST(ParallelForTest, ProgressEndsWithAllDone) {
  int last_done = -1, last_total = -1;
  ParallelFor(
      5, 2, [](int) {},
      [&](int done, int total) {
        EXPECT_LE(done, total);
        last_done = done;
        last_total = total;
      });
  EXPECT_EQ(last_done, 5);
  EXPECT_EQ(last_total, 5);
}

TEST(ParallelForTest, EmptyRangeRunsNothing) {
  int calls = 0;
  ParallelFor(0, 4, [&](int) { ++calls; });
  EXPECT_EQ(calls, 0);
}

}  // namespace
}  // namespace g2dp
