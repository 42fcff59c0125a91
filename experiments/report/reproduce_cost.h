// What `g2dp reproduce` costs, read from the committed rows rather than typed: each row records
// its job's wall time (row.wall_s, measured where it ran, mostly with two workers on two cores),
// so an experiment costs about sum(wall_s) / workers of wall time on `workers` workers of such a
// machine, when its jobs spread evenly. Failed rows count with the time they took. A doc embeds
// the table as the block `<!-- experiment: reproduce_cost -->` (experiment_report.h);
// `g2dp experiment cost --update README.md` rewrites it and `g2dp reproduce` does too.
#pragma once

#include <string>
#include <vector>

#include "experiments/report/experiment_rows.h"

namespace g2dp {

struct ExperimentCost {
  std::string name;
  bool has_rows = false;  // false: no committed rows, listed as such
  bool partial = false;   // the rows are an unfinished run's (results/partial/), not in the total
  size_t rows = 0;
  size_t failed = 0;
  double job_seconds = 0.0;  // sum of the rows' wall_s
};

ExperimentCost CostOf(const std::string& name, const std::vector<ExperimentRow>& rows);

// The cost of every experiment file of `ablations_dir` (*.yaml, by file stem, sorted) from its
// rows `results_dir`/<stem>.csv.gz, else from an unfinished run's rows
// `results_dir`/partial/<stem>.csv.gz (marked partial), else listed without rows.
std::vector<ExperimentCost> CommittedCosts(const std::string& ablations_dir,
                                           const std::string& results_dir);

// | experiment | rows | failed | jobs' wall time summed | wall time on N workers |, one line per
// experiment in the given order, then the total over the complete ones; a partial one's line
// says "so far".
std::string ReproduceCostTable(const std::vector<ExperimentCost>& costs, int workers);

}  // namespace g2dp
