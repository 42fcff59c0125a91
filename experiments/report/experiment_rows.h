// The result rows of an experiment: one per (variant, suite, mode, seed, scenario), the
// ResultRow columns after three of their own (variant, suite, seed). Appended line by line as
// runs finish; committed as a sorted, gzip-compressed CSV (results/<experiment>.csv.gz) beside a
// provenance file.
//
// Crash safety: a line is written with its newline in one write and flushed, so a writer killed
// mid-run leaves at most one torn line at the end (no newline). ReadExperimentRows drops that
// line and says so; RepairTornLastLine truncates it from the file, so the next append starts on
// a fresh line. No finished row is lost.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "experiments/report/result_table.h"

namespace g2dp {

struct ExperimentRow {
  std::string variant;
  std::string suite;
  int seed = 0;
  ResultRow row;  // row.mode and row.scenario_id complete the key
  // Open-loop diagnostics of the job's planner (experiments/assembly/open_loop_diagnostics.h),
  // kept in the diagnostics file beside the rows (diagnostics_rows.h), not in the rows file.
  std::map<std::string, double> diagnostics;

  // "variant|suite|mode|seed|scenario", unique per experiment.
  std::string Key() const;
};

// The whole file as text (.gz decompressed); empty when it does not exist.
std::string ReadMaybeGzipped(const std::string& path);
// Writes `text` to `path` (.gz: compressed), creating its folder, through a temporary file
// renamed over it, so a reader never sees half a file. Throws std::runtime_error naming the file.
void WriteMaybeGzipped(const std::string& path, const std::string& text);
bool EndsWith(const std::string& text, const std::string& suffix);
// The files of a run folder `dir` named <stem><ending> (an unsharded run's) or
// <stem>.shard-*<ending> (the shards'), sorted; none when `dir` does not exist. E.g. rows.csv and
// rows.shard-1-of-2.csv for ("rows", ".csv").
std::vector<std::filesystem::path> RunFolderFiles(const std::string& dir, const std::string& stem,
                                                  const std::string& ending);

std::string ExperimentCsvHeader();
std::string ExperimentCsvRow(const ExperimentRow& row);

// Reads a rows file (plain or .gz). A missing file gives no rows. A last line without a newline
// is dropped (*torn = true when given); any other malformed line throws std::runtime_error naming
// the file and line.
std::vector<ExperimentRow> ReadExperimentRows(const std::string& path, bool* torn = nullptr);
// Truncates a torn last line (no newline) from a plain CSV file (experiment rows, or the
// results.csv of `g2dp simulate`); returns true when it did.
bool RepairTornLastLine(const std::string& path);
// Writes `rows` sorted by Key() (duplicates: the last one wins) to `path` (.gz: compressed),
// through a temporary file renamed over it, so a reader never sees half a file.
void WriteExperimentRows(const std::string& path, std::vector<ExperimentRow> rows);
// Rows sorted by key with later duplicates replacing earlier ones.
std::vector<ExperimentRow> Deduplicated(std::vector<ExperimentRow> rows);

}  // namespace g2dp
