// The cost table of `g2dp reproduce`: the jobs' wall times summed and divided by the workers, a
// failed row counted with its time, an experiment without rows listed, the total over the rest.
#include "experiments/report/reproduce_cost.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace g2dp {
namespace {

ExperimentRow Timed(double wall_s, const std::string& status = "ok") {
  ExperimentRow r;
  r.row.wall_s = wall_s;
  r.row.status = status;
  return r;
}

TEST(ReproduceCostTest, KnownAnswer) {
  const ExperimentCost a = CostOf("a", {Timed(1800.0), Timed(1800.0), Timed(600.0, "failed")});
  EXPECT_EQ(a.rows, 3u);
  EXPECT_EQ(a.failed, 1u);
  EXPECT_DOUBLE_EQ(a.job_seconds, 4200.0);
  const ExperimentCost b = CostOf("b", {Timed(7200.0)});
  const ExperimentCost missing = CostOf("c", {});
  EXPECT_FALSE(missing.has_rows);
  const std::string table = ReproduceCostTable({a, missing, b}, 2);
  EXPECT_EQ(table,
            "| experiment | rows | failed | jobs' wall time, summed | on 2 workers |\n"
            "|---|---:|---:|---:|---:|\n"
            "| a | 3 | 1 | 1h10 | 0h35 |\n"
            "| c | no committed rows | | | |\n"
            "| b | 1 | 0 | 2h00 | 1h00 |\n"
            "| **total** | 4 | 1 | 3h10 | 1h35 |\n");
  EXPECT_THROW(ReproduceCostTable({a}, 0), std::invalid_argument);
}

}  // namespace
}  // namespace g2dp
