// The optional tables of an experiment report on hand-made rows. Failure counts: a metric below 1
// counts, a failed run counts on every metric under the default policy and on none when excluded,
// a missing variant is listed. Scores by scenario type: the means and paired deltas per type.
// Planner time: median, p90 and the ratio to the baseline over ok runs. The overview: the score
// and paired delta of each variant per (suite, mode) in one grid. No optional table appears
// unless asked for, and asking changes no other table.
#include "experiments/report/experiment_report.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace g2dp {
namespace {

ExperimentRow Row(const std::string& variant, const std::string& scenario) {
  ExperimentRow r;
  r.variant = variant;
  r.suite = "s";
  r.row.scenario_id = scenario;
  r.row.mode = "nr";
  r.row.status = "ok";
  return r;
}

std::vector<ExperimentRow> Rows() {
  std::vector<ExperimentRow> rows = {Row("A", "a"), Row("A", "b"), Row("A", "c"),
                                     Row("B", "a"), Row("B", "b"), Row("B", "c")};
  rows[1].row.scores.comfort = 0.0;  // A on b: uncomfortable, still a positive score
  rows[1].row.scores.score = 0.875;
  rows[2].row.scores.no_at_fault_collisions = 0.5;  // A on c: a multiplier half met
  rows[2].row.scores.progress_along_route = 0.4;
  rows[2].row.scores.score = 0.0;
  rows[5].row.status = "failed";  // B on c
  return rows;
}

TEST(ExperimentReportTest, FailureCountsKnownAnswer) {
  ReportOptions options;
  options.failure_counts = true;
  const std::string report = ExperimentReport(Rows(), {"A", "B", "C"}, "A", options);
  // Columns: N, then kMetricFields in order (collisions, drivable, direction, making progress,
  // progress along route, ttc, speed limit, comfort), then score 0.
  EXPECT_NE(report.find("| A | 3 | 1 | 0 | 0 | 0 | 1 | 0 | 0 | 1 | 1 |"), std::string::npos)
      << report;
  EXPECT_NE(report.find("| B | 3 | 1 | 1 | 1 | 1 | 1 | 1 | 1 | 1 | 1 |"), std::string::npos)
      << report;
  EXPECT_NE(report.find("| C | 0 | - | - | - | - | - | - | - | - | - |"), std::string::npos)
      << report;
  options.failures = FailurePolicy::kExclude;
  const std::string excluded = ExperimentReport(Rows(), {"A", "B"}, "A", options);
  EXPECT_NE(excluded.find("| B | 2 | 0 | 0 | 0 | 0 | 0 | 0 | 0 | 0 | 0 |"), std::string::npos)
      << excluded;
}

TEST(ExperimentReportTest, ByTypeKnownAnswer) {
  std::vector<ExperimentRow> rows = Rows();
  for (ExperimentRow& r : rows) r.row.scenario_type = r.row.scenario_id == "a" ? "left" : "right";
  ReportOptions options;
  options.by_type = true;
  const std::string report = ExperimentReport(rows, {"A", "B"}, "A", options);
  // left: a only (A 100, B 100); right: b and c (A (87.5 + 0) / 2, B (100 + 0 failed) / 2).
  EXPECT_NE(report.find("| Variant | left (1) | right (2) |"), std::string::npos) << report;
  EXPECT_NE(report.find("| A | 100.00 [100.00, 100.00] | 43.75 ["), std::string::npos) << report;
  EXPECT_NE(report.find("| B | 100.00 [100.00, 100.00], +0.00 [+0.00, +0.00] | 50.00 ["),
            std::string::npos)
      << report;
}

TEST(ExperimentReportTest, FailureCountsOnlyWhenAsked) {
  const std::string plain = ExperimentReport(Rows(), {"A", "B"}, "A");
  EXPECT_EQ(plain.find("Scenes below 1"), std::string::npos) << plain;
  EXPECT_EQ(plain.find("Score by scenario type"), std::string::npos) << plain;
  ReportOptions options;
  options.failure_counts = true;
  const std::string with = ExperimentReport(Rows(), {"A", "B"}, "A", options);
  EXPECT_NE(with.find("Scenes below 1 on each metric"), std::string::npos) << with;
  EXPECT_EQ(with.substr(0, plain.size()), plain);  // the other tables are unchanged
}

TEST(ExperimentReportTest, LatencyKnownAnswer) {
  std::vector<ExperimentRow> rows = Rows();
  const double ms[] = {4.0, 5.0, 9.0, 10.0, 12.0, 100.0};  // B on c failed: not counted
  for (size_t i = 0; i < rows.size(); ++i) rows[i].row.planner_ms = ms[i];
  ReportOptions options;
  options.latency = true;
  const std::string report = ExperimentReport(rows, {"A", "B", "C"}, "A", options);
  // A: median 5, p90 = 5 + 0.8 (9 - 5) = 8.2; B (ok runs 10, 12): median 11, p90 11.8, 2.2x.
  const std::string table =
      "| Variant | N | median | p90 | median / A's |\n|---|---:|---:|---:|---:|\n"
      "| A | 3 | 5.00 | 8.20 | 1.00x |\n| B | 2 | 11.00 | 11.80 | 2.20x |\n| C | 0 | - | - | - |\n";
  EXPECT_NE(report.find(table), std::string::npos) << report;
  const std::string plain = ExperimentReport(rows, {"A", "B", "C"}, "A");
  EXPECT_EQ(plain.find("Planner time per call"), std::string::npos) << plain;
  EXPECT_EQ(report.substr(0, plain.size()), plain);  // the other tables are unchanged
}

// The dependency table: both pairs' paired deltas and their difference by scenario. P+ adds 0.1 to
// P on every scenario and Q+ 0.3 to Q (constant per-scenario differences, so the intervals are
// exact): the difference of the deltas is +20 points.
TEST(ExperimentReportTest, DependencyKnownAnswer) {
  std::vector<ExperimentRow> rows;
  const double p[] = {0.5, 0.7, 0.2}, q[] = {0.4, 0.6, 0.1};
  const char* scenarios[] = {"a", "b", "c"};
  for (int i = 0; i < 3; ++i) {
    for (const auto& [variant, value] : std::vector<std::pair<std::string, double>>{
             {"P", p[i]}, {"P+", p[i] + 0.1}, {"Q", q[i]}, {"Q+", q[i] + 0.3}}) {
      rows.push_back(Row(variant, scenarios[i]));
      rows.back().row.scores.score = value;
    }
  }
  ReportOptions options;
  options.dependency = {{"P", "P+", "Q", "Q+"}, {"P", "P+", "Q", "R"}};
  const std::string report = ExperimentReport(rows, {"P", "P+", "Q", "Q+", "R"}, "P", options);
  const std::string table =
      "| first: without -> with | with - without | second: without -> with | with - without | "
      "second's minus first's [paired 95 % CI] |\n|---|---:|---|---:|---:|\n"
      "| P -> P+ | +10.00 [+10.00, +10.00] * | Q -> Q+ | +30.00 [+30.00, +30.00] * | "
      "+20.00 [+20.00, +20.00] * |\n"
      "| P -> P+ | +10.00 [+10.00, +10.00] * | Q -> R | missing | - |\n";
  EXPECT_NE(report.find(table), std::string::npos) << report;
  const std::string plain = ExperimentReport(rows, {"P", "P+", "Q", "Q+", "R"}, "P");
  EXPECT_EQ(plain.find("without -> with"), std::string::npos) << plain;
  EXPECT_EQ(report.substr(0, plain.size()), plain);  // the other tables are unchanged
}

// The comparison table: one row per (suite, mode), the paired delta of each pair, "missing" for a
// variant without rows; the report above it is unchanged.
TEST(ExperimentReportTest, ComparisonsKnownAnswer) {
  std::vector<ExperimentRow> rows;
  const double p[] = {0.5, 0.7, 0.2};
  const char* scenarios[] = {"a", "b", "c"};
  for (int i = 0; i < 3; ++i) {
    for (const auto& [variant, value] : std::vector<std::pair<std::string, double>>{
             {"P", p[i]}, {"P+", p[i] + 0.1}, {"P-", p[i] - 0.3}}) {
      rows.push_back(Row(variant, scenarios[i]));
      rows.back().row.scores.score = value;
    }
  }
  ReportOptions options;
  options.comparisons = {{"P+", "P"}, {"P-", "P+"}, {"Q", "P"}};
  const std::vector<std::string> order = {"P", "P+", "P-", "Q"};
  const std::string report = ExperimentReport(rows, order, "P", options);
  const std::string table =
      "#### Paired score deltas over the suites (failed runs: zero)\n\n"
      "| suite | mode | P+ - P | P- - P+ | Q - P |\n|---|---|---:|---:|---:|\n"
      "| s | NR | +10.00 [+10.00, +10.00] * | -40.00 [-40.00, -40.00] * | missing |\n";
  EXPECT_NE(report.find(table), std::string::npos) << report;
  const std::string plain = ExperimentReport(rows, order, "P");
  EXPECT_EQ(report.substr(0, plain.size()), plain);
}

// The overview grid: a column per (suite, mode) in the rows' order (or the experiment's),
// "missing" where a variant has no rows, a failed run's count beside the score, "all N failed"
// where failed runs are all there is; the baseline has no row in the delta grid; the tables after
// it are unchanged.
TEST(ExperimentReportTest, OverviewKnownAnswer) {
  std::vector<ExperimentRow> rows;
  const double p[] = {0.5, 0.7, 0.2};
  const char* scenarios[] = {"a", "b", "c"};
  for (const char* suite : {"s", "t"}) {
    for (int i = 0; i < 3; ++i) {
      for (const auto& [variant, value] :
           std::vector<std::pair<std::string, double>>{{"P", p[i]}, {"P+", p[i] + 0.1}}) {
        if (variant == "P+" && std::string(suite) == "t") continue;
        rows.push_back(Row(variant, scenarios[i]));
        rows.back().suite = suite;
        rows.back().row.scores.score = value;
      }
    }
  }
  rows.push_back(Row("Q", "a"));  // Q's only run failed: counted as 0, and said so
  rows.back().row.status = "failed";
  rows.push_back(Row("H", "b"));  // H has 1 of the 3 runs P has on s: said too
  rows.back().row.scores.score = p[1];
  ReportOptions options;
  options.overview = true;
  const std::vector<std::string> order = {"P", "P+", "Q", "H"};
  const std::string report = ExperimentReport(rows, order, "P", options);
  const std::string scores =
      "#### Score [95 % CI] by suite and mode (failed runs: zero)\n\n"
      "| Variant | s NR | t NR |\n|---|---:|---:|\n"
      "| P | 46.67 [";
  EXPECT_EQ(report.find(scores), 0u) << report;
  EXPECT_NE(report.find("| P+ | 56.67 ["), std::string::npos) << report;
  EXPECT_NE(
      report.find("] | missing |\n| Q | 0.00 [0.00, 0.00] (1 failed, 1 of 3 runs) | missing |\n"
                  "| H | 70.00 [70.00, 70.00] (1 of 3 runs) | missing |\n"),
      std::string::npos)
      << report;
  const std::string deltas =
      "#### Score delta vs P [paired 95 % CI] by suite and mode (failed runs: zero)\n\n"
      "| Variant | s NR | t NR |\n|---|---:|---:|\n"
      "| P+ | +10.00 [+10.00, +10.00] * | missing |\n"
      "| Q | -50.00 [-50.00, -50.00] * (1 of 3 runs) | missing |\n"
      "| H | +0.00 [+0.00, +0.00] (1 of 3 runs) | missing |\n";
  EXPECT_NE(report.find(deltas), std::string::npos) << report;
  const std::string plain = ExperimentReport(rows, order, "P");
  EXPECT_EQ(plain.find("by suite and mode"), std::string::npos) << plain;
  ASSERT_GE(report.size(), plain.size());
  EXPECT_EQ(report.substr(report.size() - plain.size()), plain);
  options.suites = {"t", "s"};  // the experiment's order, not the rows'
  const std::string reordered = ExperimentReport(rows, order, "P", options);
  EXPECT_NE(reordered.find("| Variant | t NR | s NR |"), std::string::npos) << reordered;
  EXPECT_LT(reordered.find("#### t NR"), reordered.find("#### s NR")) << reordered;
  options.failures = FailurePolicy::kExclude;  // Q's failed run left out: nothing to show
  const std::string excluded = ExperimentReport(rows, order, "P", options);
  EXPECT_NE(excluded.find("| Q | missing | all 1 failed |\n"), std::string::npos) << excluded;
}

}  // namespace
}  // namespace g2dp
