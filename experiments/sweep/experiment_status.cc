// How far a run folder is through an experiment (see experiment_status.h).
#include "experiments/sweep/experiment_status.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include "experiments/report/statistics.h"
#include "experiments/sweep/experiment_runner.h"
#include "experiments/sweep/progress.h"

namespace g2dp {
namespace {

constexpr double kPausedFactor = 20.0;  // a row above this many variant medians is left out

// Mean of the wall times not above kPausedFactor times the variant's median; 0 when none.
struct WallMeans {
  std::map<std::pair<std::string, std::string>, double> by_suite;
  std::map<std::string, double> by_variant;
};

WallMeans MeanWallTimes(const std::vector<ExperimentRow>& done) {
  std::map<std::string, std::vector<double>> of_variant;
  for (const ExperimentRow& r : done) of_variant[r.variant].push_back(r.row.wall_s);
  std::map<std::string, double> limit;
  for (const auto& [variant, walls] : of_variant) {
    limit[variant] = kPausedFactor * Quantile(walls, 0.5);
  }
  std::map<std::pair<std::string, std::string>, std::pair<double, int>> suite_sum;
  std::map<std::string, std::pair<double, int>> variant_sum;
  for (const ExperimentRow& r : done) {
    if (r.row.wall_s > limit[r.variant]) continue;
    auto& s = suite_sum[{r.variant, r.suite}];
    auto& v = variant_sum[r.variant];
    s = {s.first + r.row.wall_s, s.second + 1};
    v = {v.first + r.row.wall_s, v.second + 1};
  }
  WallMeans means;
  for (const auto& [key, sum] : suite_sum) means.by_suite[key] = sum.first / sum.second;
  for (const auto& [key, sum] : variant_sum) means.by_variant[key] = sum.first / sum.second;
  return means;
}

// w(variant, suite), else w(variant); false when the variant has no row.
bool MeanWallTime(const WallMeans& means, const ExperimentJob& job, double* wall_s) {
  const auto in_suite = means.by_suite.find({job.variant, job.suite});
  const auto in_variant = means.by_variant.find(job.variant);
  if (in_suite != means.by_suite.end()) {
    *wall_s = in_suite->second;
  } else if (in_variant != means.by_variant.end()) {
    *wall_s = in_variant->second;
  } else {
    return false;
  }
  return true;
}

// "42m07s" below an hour, else "7.4 h".
std::string Duration(double seconds) {
  if (seconds < 3600.0) return Progress::Clock(seconds);
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f h", seconds / 3600.0);
  return text;
}

}  // namespace

ExperimentStatus StatusOf(const Experiment& experiment, const std::vector<ExperimentJob>& jobs,
                          const std::vector<ExperimentRow>& rows) {
  std::vector<std::string> keys;  // keys[i] is jobs[i]'s
  for (const ExperimentJob& job : jobs) keys.push_back(JobKey(job));
  const std::set<std::string> job_keys(keys.begin(), keys.end());
  std::vector<ExperimentRow> done;
  std::set<std::string> done_keys;
  for (const ExperimentRow& r : rows) {
    if (job_keys.count(r.Key()) && done_keys.insert(r.Key()).second) done.push_back(r);
  }
  const WallMeans means = MeanWallTimes(done);
  ExperimentStatus status;
  std::map<std::pair<std::string, std::string>, StatusCell> cells;
  for (size_t i = 0; i < jobs.size(); ++i) {
    const ExperimentJob& job = jobs[i];
    StatusCell& cell = cells[{job.variant, job.suite}];
    cell.variant = job.variant;
    cell.suite = job.suite;
    ++cell.jobs;
    ++status.jobs;
    if (done_keys.count(keys[i])) {
      ++cell.done;
      ++status.done;
      continue;
    }
    double wall_s = 0.0;
    if (MeanWallTime(means, job, &wall_s)) {
      status.remaining_s += wall_s;
    } else {
      ++status.unestimated_jobs;
    }
  }
  for (const std::string& variant : experiment.Labels()) {
    for (const std::string& suite : experiment.suites) {
      const auto it = cells.find({variant, suite});
      if (it == cells.end()) continue;
      const auto mean = means.by_suite.find({variant, suite});
      it->second.mean_wall_s = mean == means.by_suite.end() ? 0.0 : mean->second;
      status.cells.push_back(it->second);
    }
  }
  return status;
}

std::vector<double> ExpectedWallTimes(const std::vector<ExperimentJob>& jobs,
                                      const std::vector<ExperimentRow>& rows) {
  const WallMeans means = MeanWallTimes(rows);
  double fallback = 0.0;
  for (const auto& [variant, mean] : means.by_variant) fallback += mean;
  fallback = means.by_variant.empty() ? 1.0 : fallback / means.by_variant.size();
  std::vector<double> out;
  for (const ExperimentJob& job : jobs) {
    double wall_s = fallback;
    MeanWallTime(means, job, &wall_s);
    out.push_back(wall_s);
  }
  return out;
}

std::string StatusReport(const ExperimentStatus& status, int workers) {
  std::ostringstream out;
  out << "| variant | suite | done / jobs | mean wall s per row |\n|---|---|---:|---:|\n";
  char line[64];
  for (const StatusCell& c : status.cells) {
    std::snprintf(line, sizeof(line), "%.2f", c.mean_wall_s);
    out << "| " << c.variant << " | " << c.suite << " | " << c.done << " / " << c.jobs << " | "
        << (c.done > 0 ? line : "-") << " |\n";
  }
  const double share = status.jobs ? 100.0 * status.done / status.jobs : 100.0;
  std::snprintf(line, sizeof(line), "%.1f", share);
  out << "\ndone: " << status.done << " of " << status.jobs << " jobs (" << line
      << " %); the rest: "
      << "about " << Duration(status.remaining_s / std::max(workers, 1)) << " on " << workers
      << " worker" << (workers == 1 ? "" : "s") << " (each variant's mean wall time per row so far";
  if (status.unestimated_jobs > 0) {
    out << "; " << status.unestimated_jobs << " jobs of variants without a row not estimated";
  }
  out << ")\n";
  return out.str();
}

}  // namespace g2dp
