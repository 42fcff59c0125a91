// The diagnostics file of an experiment: one line per (job, diagnostic), beside the rows file,
//
//   variant,suite,mode,seed,scenario,name,value
//   "Grid","tune","nr",0,"tune_following_lane_0003","oracle_overlap_3s_after",0.0123
//
// long, so that the diagnostics a planner records can change without a schema. Lines are
// appended whole as jobs finish (a kill tears at most the last one, which the reader drops).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "experiments/report/experiment_rows.h"

namespace g2dp {

// row.Key() -> diagnostic name -> value.
using DiagnosticsByKey = std::map<std::string, std::map<std::string, double>>;

std::string DiagnosticsCsvHeader();
// The lines of one row's diagnostics (none when it has none), without newlines.
std::vector<std::string> DiagnosticsCsvLines(const ExperimentRow& row);
// Reads one diagnostics file (plain or .gz; a missing file gives nothing). A last line without a
// newline is dropped; any other malformed line throws std::runtime_error naming file and line.
DiagnosticsByKey ReadDiagnostics(const std::string& path);
// Every diagnostics*.csv / diagnostics*.csv.gz file of `dir` joined (later files win).
DiagnosticsByKey ReadDiagnosticsDir(const std::string& dir);

// Joins every diagnostics*.csv file of `dir` (one header, whole lines only) into `out` (.gz:
// compressed), through a temporary file renamed over it. Returns the number of lines written
// (0: no diagnostics in `dir`, and nothing is written).
size_t MergeDiagnosticsFiles(const std::string& dir, const std::string& out);
// The diagnostics file beside a rows file: <stem>.diagnostics.csv[.gz] for <stem>.csv[.gz]
// (experiments/results/<name>.csv.gz -> <name>.diagnostics.csv.gz); other names get
// ".diagnostics.csv.gz" appended.
std::string DiagnosticsBeside(const std::string& rows_path);

}  // namespace g2dp
