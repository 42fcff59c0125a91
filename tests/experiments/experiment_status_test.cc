// experiment status: rows done per variant and suite, and the estimate of the rest from each
// variant's mean wall time per row, leaving out rows that counted a paused process.
#include "experiments/sweep/experiment_status.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace g2dp {
namespace {

Experiment TwoVariants() {
  Experiment e;
  e.name = "status";
  e.suites = {"s1", "s2"};
  e.variants = {{"A", "idm", {}, "none", {}, {}}, {"B", "idm", {}, "none", {}, {}}};
  return e;
}

std::vector<ExperimentJob> Jobs(const Experiment& e, int scenes) {
  std::vector<ExperimentJob> jobs;
  for (const std::string& suite : e.suites) {
    for (const ExperimentVariant& v : e.variants) {
      for (int k = 0; k < scenes; ++k) {
        jobs.push_back(
            {v.label, suite, "nr", 0, suite + "/" + suite + "_" + std::to_string(k) + ".json.gz"});
      }
    }
  }
  return jobs;
}

ExperimentRow Row(const std::string& variant, const std::string& suite, int k, double wall_s) {
  ExperimentRow row{variant, suite, 0, {}, {}};
  row.row.mode = "nr";
  row.row.scenario_id = suite + "_" + std::to_string(k);
  row.row.wall_s = wall_s;
  return row;
}

TEST(ExperimentStatusTest, CountsDoneRowsAndEstimatesTheRest) {
  const Experiment e = TwoVariants();
  // A: 3 of 4 done on s1 (1, 2 and a paused 600 s), none on s2; B: nothing.
  const std::vector<ExperimentRow> rows = {Row("A", "s1", 0, 1.0), Row("A", "s1", 1, 2.0),
                                           Row("A", "s1", 2, 600.0), Row("A", "s1", 2, 3.0),
                                           Row("A", "other", 0, 5.0)};
  const ExperimentStatus status = StatusOf(e, Jobs(e, 4), rows);
  EXPECT_EQ(status.jobs, 16u);
  EXPECT_EQ(status.done, 3u);  // the duplicate and the row of no job do not count
  ASSERT_EQ(status.cells.size(), 4u);
  EXPECT_EQ(status.cells[0].variant, "A");
  EXPECT_EQ(status.cells[0].suite, "s1");
  EXPECT_EQ(status.cells[0].done, 3u);
  EXPECT_DOUBLE_EQ(status.cells[0].mean_wall_s, 1.5);  // the 600 s row is left out
  EXPECT_EQ(status.cells[1].suite, "s2");
  EXPECT_EQ(status.cells[2].variant, "B");
  // A's 1 missing job on s1 and its 4 on s2 at 1.5 s; B's 8 jobs have no estimate.
  EXPECT_DOUBLE_EQ(status.remaining_s, 7.5);
  EXPECT_EQ(status.unestimated_jobs, 8u);
  const std::string report = StatusReport(status, 2);
  EXPECT_NE(report.find("| A | s1 | 3 / 4 | 1.50 |"), std::string::npos) << report;
  EXPECT_NE(report.find("| B | s2 | 0 / 4 | - |"), std::string::npos) << report;
  EXPECT_NE(report.find("done: 3 of 16 jobs (18.8 %)"), std::string::npos) << report;
  EXPECT_NE(report.find("about 0m04s on 2 workers"), std::string::npos) << report;
  EXPECT_NE(report.find("8 jobs of variants without a row not estimated"), std::string::npos);
}

TEST(ExperimentStatusTest, LongRestsAreGivenInHours) {
  const Experiment e = TwoVariants();
  std::vector<ExperimentRow> rows;
  for (const char* v : {"A", "B"}) rows.push_back(Row(v, "s1", 0, 3600.0));
  const ExperimentStatus status = StatusOf(e, Jobs(e, 4), rows);
  EXPECT_EQ(status.unestimated_jobs, 0u);
  EXPECT_DOUBLE_EQ(status.remaining_s, 14 * 3600.0);
  EXPECT_NE(StatusReport(status, 1).find("about 14.0 h on 1 worker ("), std::string::npos);
}

// The ETA's weights: each job's suite mean, else its variant's, else the mean of the variants'
// means; 1 s each without any row.
TEST(ExperimentStatusTest, ExpectedWallTimesOfJobs) {
  Experiment e = TwoVariants();
  e.variants.push_back({"C", "idm", {}, "none", {}, {}});
  const std::vector<ExperimentRow> rows = {Row("A", "s1", 0, 1.0), Row("A", "s1", 1, 3.0),
                                           Row("A", "s2", 0, 6.0), Row("B", "s2", 0, 4.0)};
  const std::vector<ExperimentJob> jobs = {{"A", "s1", "nr", 0, "s1/s1_5.json.gz"},
                                           {"A", "s2", "nr", 0, "s2/s2_5.json.gz"},
                                           {"B", "s1", "nr", 0, "s1/s1_5.json.gz"},
                                           {"C", "s1", "nr", 0, "s1/s1_5.json.gz"}};
  // A: s1 2, s2 6, over its rows 10/3; B: s1 unseen, its mean 4; C: no row, (10/3 + 4) / 2.
  const std::vector<double> w = ExpectedWallTimes(jobs, rows);
  ASSERT_EQ(w.size(), 4u);
  EXPECT_DOUBLE_EQ(w[0], 2.0);
  EXPECT_DOUBLE_EQ(w[1], 6.0);
  EXPECT_DOUBLE_EQ(w[2], 4.0);
  EXPECT_DOUBLE_EQ(w[3], (10.0 / 3.0 + 4.0) / 2.0);
  EXPECT_EQ(ExpectedWallTimes(jobs, {}), std::vector<double>(4, 1.0));
}

}  // namespace
}  // namespace g2dp
