// `g2dp experiment run`: the jobs of an experiment (experiment.h) in parallel workers, one row
// appended to the rows file per finished job (experiments/report/experiment_rows.h).
//
// Resume: rows already in a rows file of the folder (its own, rows.csv, the other shards') are
// skipped, so a rerun after an interruption (a kill, a Slurm preemption) does only what is
// missing, and shards go on from rows seeded into rows.csv; a torn last line is repaired first. A
// job that throws (a bad scenario file, a planner that cannot be built, a simulator error)
// becomes a failed row with its error, and the run goes on. Rows do not depend on the worker
// count or the shard split: every random draw is seeded by (seed, scenario id, step), and each job
// builds its own planner.
//
// Shards: with --shard K/N a process runs jobs K-1, K-1+N, ... and writes its own rows file,
// rows.shard-K-of-N.csv; `g2dp experiment merge` joins the folder's files (MergeShardRows).
// Workers of one process solve Ipopt NLPs one at a time (sequential MUMPS is not thread-safe,
// refine/ipopt_refiner.cc), so for `ipopt` variants shards as processes are the faster split:
// `--shard 1/2 --threads 1` and `--shard 2/2 --threads 1` side by side.
#pragma once

#include <string>
#include <vector>

#include "experiments/report/experiment_rows.h"
#include "experiments/sweep/experiment.h"

namespace g2dp {

struct RunOptions {
  std::string out_dir;   // rows and provenance land here
  int threads = 0;       // workers; 0: all cores
  Shard shard;           // 1/1: everything
  int interactive = -1;  // progress line: -1 by isatty(stderr), 0 log lines, 1 live line
};

struct RunSummary {
  std::string rows_path;
  size_t jobs = 0;     // this shard's jobs
  size_t skipped = 0;  // already in the rows file
  size_t ran = 0;
  size_t failed = 0;      // of those that ran
  bool repaired = false;  // a torn last line was removed
  double wall_s = 0.0;
};

// The rows file of a shard in `out_dir`: rows.csv for 1/1, rows.shard-K-of-N.csv otherwise.
std::string RowsPath(const std::string& out_dir, const Shard& shard);

// Its diagnostics file (experiments/report/diagnostics_rows.h): diagnostics.csv, or
// diagnostics.shard-K-of-N.csv.
std::string DiagnosticsPath(const std::string& out_dir, const Shard& shard);
// The key of the row a job will produce (ExperimentRow::Key), before it runs: the scenario id is
// taken to be the file name up to its first dot (true of every suite g2dp writes); a file whose
// id differs is rerun on resume, and its row is not appended twice.
std::string JobKey(const ExperimentJob& job);

// Runs the experiment's jobs of `options.shard` that no rows file of the folder holds.
RunSummary RunExperiment(const Experiment& experiment, const RunOptions& options);

// Every rows file of `out_dir` (rows.csv and rows.shard-*.csv) joined, deduplicated and sorted.
std::vector<ExperimentRow> MergeShardRows(const std::string& out_dir);

}  // namespace g2dp
