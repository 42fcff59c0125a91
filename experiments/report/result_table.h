// Simulation result rows (one per scenario and mode), their CSV file, and the aggregation of
// nuplan_metrics.md section 3: suite score = mean of scenario scores (x100), per scenario type and
// per metric, printed as Markdown tables in the paper's format.
#pragma once

#include <iosfwd>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "evaluation/metrics.h"

namespace g2dp {

struct ResultRow {
  std::string scenario_id;
  std::string scenario_type;
  std::string mode;  // "nr" / "r"
  std::string planner;
  std::string status = "ok";  // "ok" or "failed"
  std::string error;
  MetricScores scores;
  double planner_ms = 0.0;  // mean planner time per step
  double wall_s = 0.0;      // simulation + metrics wall time
};

// The CSV header line (no newline) and one row in the same column order. Text fields are quoted.
std::string CsvHeader();
std::string CsvRow(const ResultRow& row);
// Reads a result CSV; throws std::runtime_error naming the file and line on a malformed row.
// A missing file gives no rows.
std::vector<ResultRow> ReadResultCsv(const std::string& path);
// A text field quoted for CSV (" doubled, line breaks as spaces).
std::string CsvQuote(const std::string& text);
// The fields of one CSV line (quotes removed, "" unescaped).
std::vector<std::string> SplitCsvLine(const std::string& line);
// The row held by fields[offset ..] in CsvHeader()'s order; throws std::runtime_error starting
// with `where` (e.g. "file.csv:12") on a wrong field count or a bad number.
ResultRow ParseResultFields(const std::vector<std::string>& fields, size_t offset,
                            const std::string& where);

// Mean score x 100 and per-metric means over rows with status ok (failed rows score 0 and count).
struct Aggregate {
  int scenarios = 0;
  int failed = 0;
  double score = 0.0;                     // x 100
  std::map<std::string, double> metrics;  // metric name -> mean x 100
};
Aggregate AggregateRows(const std::vector<ResultRow>& rows);
// Rows grouped: planner -> mode -> rows; and type -> rows for one planner and mode.
std::map<std::string, std::map<std::string, std::vector<ResultRow>>> GroupByPlannerMode(
    const std::vector<ResultRow>& rows);

// | Planner | <suite> NR | <suite> R |, one line per planner, scores x100 with 2 decimals.
std::string MarkdownScoreTable(const std::vector<ResultRow>& rows, const std::string& suite);
// Per-metric and per-type breakdowns for every planner and mode.
std::string MarkdownBreakdown(const std::vector<ResultRow>& rows);

}  // namespace g2dp
