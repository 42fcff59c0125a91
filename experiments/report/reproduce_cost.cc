// The cost table of `g2dp reproduce` from committed rows (see reproduce_cost.h).
#include "experiments/report/reproduce_cost.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace g2dp {
namespace {

// h:mm of a duration in seconds.
std::string HoursMinutes(double seconds) {
  const long minutes = std::lround(seconds / 60.0);
  std::ostringstream out;
  out << minutes / 60 << "h" << (minutes % 60 < 10 ? "0" : "") << minutes % 60;
  return out.str();
}

}  // namespace

ExperimentCost CostOf(const std::string& name, const std::vector<ExperimentRow>& rows) {
  ExperimentCost cost;
  cost.name = name;
  cost.has_rows = !rows.empty();
  cost.rows = rows.size();
  for (const ExperimentRow& r : rows) {
    cost.job_seconds += r.row.wall_s;
    if (r.row.status != "ok") ++cost.failed;
  }
  return cost;
}

std::vector<ExperimentCost> CommittedCosts(const std::string& ablations_dir,
                                           const std::string& results_dir) {
  namespace fs = std::filesystem;
  std::vector<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(ablations_dir)) {
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  std::vector<ExperimentCost> costs;
  for (const std::string& name : names) {
    costs.push_back(CostOf(name, ReadExperimentRows(results_dir + "/" + name + ".csv.gz")));
    if (costs.back().has_rows) continue;
    costs.back() = CostOf(name, ReadExperimentRows(results_dir + "/partial/" + name + ".csv.gz"));
    costs.back().partial = costs.back().has_rows;
  }
  return costs;
}

std::string ReproduceCostTable(const std::vector<ExperimentCost>& costs, int workers) {
  if (workers < 1) throw std::invalid_argument("workers must be >= 1");
  std::ostringstream out;
  out << "| experiment | rows | failed | jobs' wall time, summed | on " << workers
      << " workers |\n|---|---:|---:|---:|---:|\n";
  ExperimentCost total;
  for (const ExperimentCost& c : costs) {
    if (!c.has_rows) {
      out << "| " << c.name << " | no committed rows | | | |\n";
      continue;
    }
    const std::string so_far = c.partial ? " so far" : "";
    out << "| " << c.name << " | " << c.rows << (c.partial ? " so far (partial)" : "") << " | "
        << c.failed << " | " << HoursMinutes(c.job_seconds) << so_far << " | "
        << HoursMinutes(c.job_seconds / workers) << so_far << " |\n";
    if (c.partial) continue;
    total.rows += c.rows;
    total.failed += c.failed;
    total.job_seconds += c.job_seconds;
  }
  out << "| **total** (complete tables) | " << total.rows << " | " << total.failed << " | "
      << HoursMinutes(total.job_seconds) << " | " << HoursMinutes(total.job_seconds / workers)
      << " |\n";
  return out.str();
}

}  // namespace g2dp
