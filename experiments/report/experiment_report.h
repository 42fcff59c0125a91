// Tables of an experiment's rows with confidence intervals (statistics.h): one pair of Markdown
// tables per (suite, mode), variants in the experiment's order.
//
//   overview (ReportOptions::overview), first: the paper's layout, | Variant | <suite> NR |
//                 <suite> R | ... |, the score "value [CI]" of each variant per (suite, mode)
//                 ("(N failed)" after it where N runs failed), then the same grid of paired
//                 deltas to the baseline.
//   score table:  | Variant | N | failed | score [95 % CI] | delta to the baseline [paired 95 % CI]
//   | metric table: | Variant | <metric> ... |  cells "value [CI]", and for the other variants also
//                 "delta [paired CI]"; " *" marks a delta whose interval excludes 0.
//   failure counts (ReportOptions::failure_counts): | Variant | N | <metric> ... | score 0 |, the
//                 units on which each metric of kMetricFields is below 1 (a multiplier or a
//                 weighted metric not fully met) and the units that score 0.
//   latency (ReportOptions::latency): | Variant | N | median | p90 | median / baseline's |, the
//                 planner time per call in ms (each run's mean, `planner_ms`) over the variant's
//                 ok runs: the cost column of a table whose variants differ in cost.
//   by type (ReportOptions::by_type): | Variant | <scenario type> ... |, each cell the score of the
//                 variant's units of that type "value [CI]", and for the other variants also the
//                 paired delta on them.
//
// Units: a (scenario, seed) pair. Every statistic is x 100 (the nuPlan score convention). A
// variant is compared with the baseline on the units both have, so a delta is a paired difference
// of means. Failed runs (status failed) score 0 under the default policy, as the suite score does
// (nuplan_metrics.md section 3), and their count is shown; FailurePolicy::kExclude drops them
// (from both sides of a pair), as nuPlan's aggregator, which never sees a failed simulation.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "experiments/report/experiment_rows.h"
#include "experiments/report/statistics.h"

namespace g2dp {

enum class FailurePolicy { kCountAsZero, kExclude };
const char* FailurePolicyToString(FailurePolicy policy);
FailurePolicy StringToFailurePolicy(const std::string& name);  // zero | exclude; throws otherwise

struct ReportOptions {
  FailurePolicy failures = FailurePolicy::kCountAsZero;
  BootstrapOptions bootstrap;
  // Columns of the metric table (names of MetricScores fields, ResultRow columns).
  std::vector<std::string> metrics = {"no_at_fault_collisions", "drivable_area_compliance",
                                      "ttc_within_bound",       "progress_along_route",
                                      "making_progress",        "comfort"};
  // The order of the (suite, mode) sections and columns: by these lists (an experiment's
  // `suites` and `modes`), then those they do not name in the rows' order.
  std::vector<std::string> suites;
  std::vector<std::string> modes;
  bool overview = false;        // begin with the score and delta tables over every (suite, mode)
  bool failure_counts = false;  // add the failure-count table of each (suite, mode)
  bool by_type = false;         // add the score table by scenario type of each (suite, mode)
  bool latency = false;         // add the planner-time table of each (suite, mode)
  // Comparisons {without_1, with_1, without_2, with_2} of variant labels: add each pair's paired
  // score delta (with - without) and the difference of the two, paired by scenario (the mean over
  // shared scenarios of (with_2 - without_2) - (with_1 - without_1)), e.g. the refinement
  // dependency of two planners.
  std::vector<std::array<std::string, 4>> dependency;
  // Pairs {A, B} of variant labels: add one last table, a row per (suite, mode) and a column per
  // pair, of the paired score delta A - B (a summary of what the sections above hold).
  std::vector<std::array<std::string, 2>> comparisons;
};

// The (suite, mode) pairs of `rows`, in the order of options.suites, then of options.modes; the
// pairs they do not name after those, in the rows' order.
std::vector<std::pair<std::string, std::string>> ReportSuiteModes(
    const std::vector<ExperimentRow>& rows, const ReportOptions& options);

// One variant's value of `column` (score or a metric) on each unit, and the units' keys.
struct UnitValues {
  std::vector<std::string> units;  // "scenario|seed", sorted
  std::vector<double> values;      // x 1 (not x 100)
  int failed = 0;
};
UnitValues ValuesOf(const std::vector<ExperimentRow>& rows, const std::string& variant,
                    const std::string& suite, const std::string& mode, const std::string& column,
                    FailurePolicy failures);

// The paired delta of `variant` against `baseline` on their shared units (x 100).
Interval PairedDelta(const UnitValues& baseline, const UnitValues& variant,
                     const BootstrapOptions& options);

// The Markdown report of `rows` for the variants in `order` (a variant without rows is listed as
// missing, never dropped), deltas against `baseline`. Throws std::invalid_argument when the
// baseline is not in `order`.
std::string ExperimentReport(const std::vector<ExperimentRow>& rows,
                             const std::vector<std::string>& order, const std::string& baseline,
                             const ReportOptions& options = {});

// A doc embeds a report between the lines `<!-- experiment: NAME -->` and
// `<!-- /experiment: NAME -->`.
bool HasExperimentBlock(const std::string& text, const std::string& name);
// `text` with the body of experiment `name`'s block replaced by `report`; throws
// std::runtime_error naming `doc` when the block is missing or unclosed.
std::string WithExperimentBlock(const std::string& text, const std::string& name,
                                const std::string& report, const std::string& doc);

}  // namespace g2dp
