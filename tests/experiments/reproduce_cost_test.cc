// The cost table of `g2dp reproduce`: the jobs' wall times summed and divided by the workers, a
// failed row counted with its time, an experiment without rows listed, an unfinished run's rows
// (results/partial/) shown "so far" and left out of the total over the rest.
#include "experiments/report/reproduce_cost.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace g2dp {
namespace {

ExperimentRow Timed(double wall_s, const std::string& status = "ok",
                    const std::string& scenario = "s") {
  ExperimentRow r;
  r.variant = "v";
  r.suite = "tune";
  r.row.mode = "nr";
  r.row.scenario_id = scenario;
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
  ExperimentCost unfinished = CostOf("d", {Timed(3600.0)});
  unfinished.partial = true;
  const std::string table = ReproduceCostTable({a, missing, b, unfinished}, 2);
  EXPECT_EQ(table,
            "| experiment | rows | failed | jobs' wall time, summed | on 2 workers |\n"
            "|---|---:|---:|---:|---:|\n"
            "| a | 3 | 1 | 1h10 | 0h35 |\n"
            "| c | no committed rows | | | |\n"
            "| b | 1 | 0 | 2h00 | 1h00 |\n"
            "| d | 1 so far (partial) | 0 | 1h00 so far | 0h30 so far |\n"
            "| **total** (complete tables) | 4 | 1 | 3h10 | 1h35 |\n");
  EXPECT_THROW(ReproduceCostTable({a}, 0), std::invalid_argument);
}

// Committed rows first, an unfinished run's rows only where an experiment has none committed.
TEST(ReproduceCostTest, CommittedCostsReadPartialRowsWhereNoneAreCommitted) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("g2dp_cost_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "ablations");
  fs::create_directories(dir / "results" / "partial");
  for (const char* name : {"done", "half", "none"}) {
    std::ofstream((dir / "ablations" / (std::string(name) + ".yaml")).string()) << "name: x\n";
  }
  const std::string results = (dir / "results").string();
  WriteExperimentRows(results + "/done.csv.gz", {Timed(60.0, "ok", "a"), Timed(60.0, "ok", "b")});
  WriteExperimentRows(results + "/partial/done.csv.gz", {Timed(1.0)});  // superseded
  WriteExperimentRows(results + "/partial/half.csv.gz", {Timed(30.0)});
  const std::vector<ExperimentCost> costs = CommittedCosts((dir / "ablations").string(), results);
  ASSERT_EQ(costs.size(), 3u);
  EXPECT_EQ(costs[0].name, "done");
  EXPECT_FALSE(costs[0].partial);
  EXPECT_DOUBLE_EQ(costs[0].job_seconds, 120.0);
  EXPECT_EQ(costs[1].name, "half");
  EXPECT_TRUE(costs[1].partial);
  EXPECT_EQ(costs[1].rows, 1u);
  EXPECT_FALSE(costs[2].has_rows);
  EXPECT_FALSE(costs[2].partial);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace g2dp
