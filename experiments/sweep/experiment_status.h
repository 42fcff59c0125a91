// `g2dp experiment status`: how far a run folder is through an experiment's jobs, and what the
// rest will take, for runs longer than one sitting (main_table: 11h19 on two processes).
//
// Per variant and suite: the jobs, the rows done (a row of any rows file of the folder whose key
// is a job's, JobKey), and the mean wall time per done row. The estimate of the rest is
//   remaining = sum over the jobs not done of  w(variant, suite),
// w the mean wall_s of that variant's done rows on that suite, else on any suite; a variant
// without rows is not estimated and its jobs are counted as such. Rows above 20 times the
// variant's median wall_s are left out of w: they counted a stopped process (SIGSTOP) or a
// machine that was busy with something else, not the job.
#pragma once

#include <string>
#include <vector>

#include "experiments/report/experiment_rows.h"
#include "experiments/sweep/experiment.h"

namespace g2dp {

struct StatusCell {
  std::string variant;
  std::string suite;
  size_t jobs = 0;
  size_t done = 0;
  double mean_wall_s = 0.0;  // of the done rows kept for the estimate; 0 when none
};

struct ExperimentStatus {
  std::vector<StatusCell> cells;  // variants in the experiment's order, then suites
  size_t jobs = 0;
  size_t done = 0;
  double remaining_s = 0.0;     // summed job time of the jobs not done (one worker)
  size_t unestimated_jobs = 0;  // not done, of variants without any row
};

ExperimentStatus StatusOf(const Experiment& experiment, const std::vector<ExperimentJob>& jobs,
                          const std::vector<ExperimentRow>& rows);

// Each job's expected wall time from `rows`: w(variant, suite) as above, a variant without rows
// the mean of the other variants' means, 1 s when no row has one. The weights of a run's ETA
// (Progress), so that an experiment whose variants differ in cost is not timed by the first few.
std::vector<double> ExpectedWallTimes(const std::vector<ExperimentJob>& jobs,
                                      const std::vector<ExperimentRow>& rows);

// | variant | suite | done / jobs | mean wall s per row |, then a summary line: the share done
// and the rest's wall time on `workers` workers.
std::string StatusReport(const ExperimentStatus& status, int workers);

}  // namespace g2dp
