// Experiment tables with bootstrap intervals (see experiment_report.h).
#include "experiments/report/experiment_report.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "evaluation/metrics.h"

namespace g2dp {
namespace {

double ColumnOf(const MetricScores& scores, const std::string& column) {
  if (column == "score") return scores.score;
  for (const MetricField& m : kMetricFields) {
    if (column == m.name) return scores.*m.value;
  }
  throw std::invalid_argument("report: unknown column '" + column + "'");
}

std::string Unit(const ExperimentRow& r) {
  return r.row.scenario_id + "|" + std::to_string(r.seed);
}

// The values of `b` on the units it shares with `a`, and a's on the same units (and, when asked,
// those units).
void Shared(const UnitValues& a, const UnitValues& b, std::vector<double>* va,
            std::vector<double>* vb, std::vector<std::string>* units = nullptr) {
  std::map<std::string, double> in_b;
  for (size_t i = 0; i < b.units.size(); ++i) in_b[b.units[i]] = b.values[i];
  for (size_t i = 0; i < a.units.size(); ++i) {
    const auto it = in_b.find(a.units[i]);
    if (it == in_b.end()) continue;
    va->push_back(a.values[i]);
    vb->push_back(it->second);
    if (units != nullptr) units->push_back(a.units[i]);
  }
}

Interval Scaled(Interval i, double scale) {
  i.estimate *= scale;
  i.low *= scale;
  i.high *= scale;
  return i;
}

std::string Cell(const Interval& i, bool delta) { return FormatInterval(i, 1.0, delta); }

// The index of `name` in `order`, or order.size() when it is not there.
size_t RankIn(const std::vector<std::string>& order, const std::string& name) {
  return static_cast<size_t>(std::find(order.begin(), order.end(), name) - order.begin());
}

void ScoreTable(std::ostream& out, const std::vector<ExperimentRow>& rows,
                const std::vector<std::string>& order, const std::string& baseline,
                const std::string& suite, const std::string& mode, const ReportOptions& options) {
  const UnitValues base = ValuesOf(rows, baseline, suite, mode, "score", options.failures);
  out << "| Variant | N | failed | score [95 % CI] | vs " << baseline << " [paired 95 % CI] |\n"
      << "|---|---:|---:|---:|---:|\n";
  std::vector<double> half_widths;
  for (const std::string& variant : order) {
    const UnitValues v = ValuesOf(rows, variant, suite, mode, "score", options.failures);
    if (v.values.empty()) {
      out << "| " << variant << " | 0 | - | missing | - |\n";
      continue;
    }
    const Interval absolute = Scaled(BootstrapMean(v.values, options.bootstrap), 100.0);
    out << "| " << variant << " | " << v.values.size() << " | " << v.failed << " | "
        << Cell(absolute, false) << " | ";
    if (variant == baseline || base.values.empty()) {
      out << "- |\n";
      continue;
    }
    const Interval delta = PairedDelta(base, v, options.bootstrap);
    half_widths.push_back(delta.half_width());
    out << Cell(delta, true) << " |\n";
  }
  if (!half_widths.empty()) {
    double mean = 0.0;
    for (double h : half_widths) mean += h;
    mean /= static_cast<double>(half_widths.size());
    char buffer[64];
    std::snprintf(buffer, sizeof(buffer), "%.2f", mean);
    out << "\nPaired 95 % interval half-width of a score delta: +-" << buffer
        << " points (mean over the variants).\n";
  }
}

void MetricTable(std::ostream& out, const std::vector<ExperimentRow>& rows,
                 const std::vector<std::string>& order, const std::string& baseline,
                 const std::string& suite, const std::string& mode, const ReportOptions& options) {
  out << "| Variant |";
  for (const std::string& m : options.metrics) out << " " << m << " |";
  out << "\n|---|";
  for (size_t k = 0; k < options.metrics.size(); ++k) out << "---:|";
  out << "\n";
  std::vector<UnitValues> base;  // the baseline's values of each metric, read once
  for (const std::string& metric : options.metrics) {
    base.push_back(ValuesOf(rows, baseline, suite, mode, metric, options.failures));
  }
  for (const std::string& variant : order) {
    out << "| " << variant << " |";
    for (size_t m = 0; m < options.metrics.size(); ++m) {
      const UnitValues v =
          ValuesOf(rows, variant, suite, mode, options.metrics[m], options.failures);
      if (v.values.empty()) {
        out << " missing |";
        continue;
      }
      out << " " << Cell(Scaled(BootstrapMean(v.values, options.bootstrap), 100.0), false);
      if (variant != baseline && !base[m].values.empty()) {
        out << ", " << Cell(PairedDelta(base[m], v, options.bootstrap), true);
      }
      out << " |";
    }
    out << "\n";
  }
}

// Units of each variant on which each metric is below 1, and those that score 0 (failed runs
// count as 0 under kCountAsZero).
void FailureCountTable(std::ostream& out, const std::vector<ExperimentRow>& rows,
                       const std::vector<std::string>& order, const std::string& suite,
                       const std::string& mode, const ReportOptions& options) {
  out << "Scenes below 1 on each metric:\n\n| Variant | N |";
  for (const MetricField& m : kMetricFields) out << " " << m.name << " |";
  out << " score 0 |\n|---|---:|";
  for (size_t k = 0; k <= kMetricFields.size(); ++k) out << "---:|";
  out << "\n";
  auto below = [](const UnitValues& v, double bound) {
    return std::count_if(v.values.begin(), v.values.end(), [&](double x) { return x < bound; });
  };
  for (const std::string& variant : order) {
    const UnitValues score = ValuesOf(rows, variant, suite, mode, "score", options.failures);
    out << "| " << variant << " | " << score.values.size() << " |";
    if (score.values.empty()) {
      for (size_t k = 0; k <= kMetricFields.size(); ++k) out << " - |";
      out << "\n";
      continue;
    }
    for (const MetricField& m : kMetricFields) {
      out << " " << below(ValuesOf(rows, variant, suite, mode, m.name, options.failures), 1.0)
          << " |";
    }
    out << " " << below(score, 1e-12) << " |\n";
  }
}

// with - without on the units both share.
UnitValues DifferenceOf(const UnitValues& without, const UnitValues& with) {
  UnitValues out;
  std::vector<double> before;
  Shared(without, with, &before, &out.values, &out.units);
  for (size_t i = 0; i < before.size(); ++i) out.values[i] -= before[i];
  return out;
}

// Runs of one variant on one (suite, mode): its scored units, and its failed runs when those are
// left out of the values.
size_t RunsOf(const UnitValues& v, FailurePolicy failures) {
  return v.values.size() + (failures == FailurePolicy::kExclude ? v.failed : 0);
}

// " (3 failed, 21 of 268 runs)": what a cell holds beyond its value, or "".
std::string CellNote(int failed, size_t runs, size_t most) {
  std::string note;
  if (failed > 0) note = std::to_string(failed) + " failed";
  if (runs < most) {
    note +=
        (note.empty() ? "" : ", ") + std::to_string(runs) + " of " + std::to_string(most) + " runs";
  }
  return note.empty() ? "" : " (" + note + ")";
}

// The paper's layout: a row per variant, a column per (suite, mode); each cell the score
// "value [CI]" (deltas: false), or the paired delta to the baseline (deltas: true, the baseline's
// row left out). A cell says how many of its runs failed, and how many runs it holds when that is
// fewer than the column's most (an experiment still running): such a cell is not yet comparable.
void OverviewTable(std::ostream& out, const std::vector<ExperimentRow>& rows,
                   const std::vector<std::string>& order, const std::string& baseline, bool deltas,
                   const ReportOptions& options) {
  const auto suite_modes = ReportSuiteModes(rows, options);
  out << "#### "
      << (deltas ? "Score delta vs " + baseline + " [paired 95 % CI]" : "Score [95 % CI]")
      << " by suite and mode (failed runs: " << FailurePolicyToString(options.failures)
      << ")\n\n| Variant |";
  for (const auto& [suite, mode] : suite_modes) {
    out << " " << suite << " " << (mode == "nr" ? "NR" : "R") << " |";
  }
  out << "\n|---|";
  for (size_t k = 0; k < suite_modes.size(); ++k) out << "---:|";
  out << "\n";
  // Every cell's scores, read once; the baseline's (read even when it is not in `order`) and the
  // most runs any variant has in each column.
  const auto scores_of = [&](const std::string& variant) {
    std::vector<UnitValues> columns;
    for (const auto& [suite, mode] : suite_modes) {
      columns.push_back(ValuesOf(rows, variant, suite, mode, "score", options.failures));
    }
    return columns;
  };
  std::vector<std::vector<UnitValues>> scores;
  for (const std::string& variant : order) scores.push_back(scores_of(variant));
  const std::vector<UnitValues> base = scores_of(baseline);
  std::vector<size_t> most(suite_modes.size(), 0);
  for (const std::vector<UnitValues>& columns : scores) {
    for (size_t k = 0; k < columns.size(); ++k) {
      most[k] = std::max(most[k], RunsOf(columns[k], options.failures));
    }
  }
  for (size_t i = 0; i < order.size(); ++i) {
    if (deltas && order[i] == baseline) continue;
    out << "| " << order[i] << " |";
    for (size_t k = 0; k < suite_modes.size(); ++k) {
      const UnitValues& v = scores[i][k];
      std::vector<double> shared_base, shared_v;  // a delta needs a unit both have
      if (deltas) Shared(base[k], v, &shared_base, &shared_v);
      const std::string failed = std::to_string(v.failed) + " failed";
      if (v.values.empty() || (deltas && shared_v.empty())) {
        out << " " << (v.values.empty() && v.failed > 0 ? "all " + failed : "missing") << " |";
      } else if (deltas) {
        out << " " << Cell(PairedDelta(base[k], v, options.bootstrap), true)
            << CellNote(0, shared_v.size(), most[k]) << " |";
      } else {
        out << " " << Cell(Scaled(BootstrapMean(v.values, options.bootstrap), 100.0), false)
            << CellNote(v.failed, RunsOf(v, options.failures), most[k]) << " |";
      }
    }
    out << "\n";
  }
}

void DependencyTable(std::ostream& out, const std::vector<ExperimentRow>& rows,
                     const std::string& suite, const std::string& mode,
                     const ReportOptions& options) {
  out << "| first: without -> with | with - without | second: without -> with | with - without | "
         "second's minus first's [paired 95 % CI] |\n|---|---:|---|---:|---:|\n";
  for (const std::array<std::string, 4>& c : options.dependency) {
    UnitValues delta[2];
    for (int k = 0; k < 2; ++k) {
      const UnitValues without = ValuesOf(rows, c[2 * k], suite, mode, "score", options.failures);
      const UnitValues with = ValuesOf(rows, c[2 * k + 1], suite, mode, "score", options.failures);
      delta[k] = DifferenceOf(without, with);
      out << "| " << c[2 * k] << " -> " << c[2 * k + 1] << " | "
          << (delta[k].values.empty() ? "missing"
                                      : Cell(PairedDelta(without, with, options.bootstrap), true))
          << " ";
    }
    const bool both = !delta[0].values.empty() && !delta[1].values.empty();
    out << "| " << (both ? Cell(PairedDelta(delta[0], delta[1], options.bootstrap), true) : "-")
        << " |\n";
  }
}

void ComparisonTable(std::ostream& out, const std::vector<ExperimentRow>& rows,
                     const ReportOptions& options) {
  out << "#### Paired score deltas over the suites (failed runs: "
      << FailurePolicyToString(options.failures) << ")\n\n| suite | mode |";
  for (const auto& [a, b] : options.comparisons) out << " " << a << " - " << b << " |";
  out << "\n|---|---|";
  for (size_t i = 0; i < options.comparisons.size(); ++i) out << "---:|";
  out << "\n";
  for (const auto& [suite, mode] : ReportSuiteModes(rows, options)) {
    out << "| " << suite << " | " << (mode == "nr" ? "NR" : "R") << " |";
    for (const auto& [a, b] : options.comparisons) {
      const UnitValues with = ValuesOf(rows, a, suite, mode, "score", options.failures);
      const UnitValues without = ValuesOf(rows, b, suite, mode, "score", options.failures);
      std::vector<double> before, after;
      Shared(without, with, &before, &after);
      out << " "
          << (before.empty() ? "missing"
                             : Cell(PairedDelta(without, with, options.bootstrap), true))
          << " |";
    }
    out << "\n";
  }
}

// Each run's mean planner time per call over the variant's ok runs: median, p90 and the median's
// ratio to the baseline's.
void LatencyTable(std::ostream& out, const std::vector<ExperimentRow>& rows,
                  const std::vector<std::string>& order, const std::string& baseline,
                  const std::string& suite, const std::string& mode) {
  auto call_ms = [&](const std::string& variant) {
    std::vector<double> ms;
    for (const ExperimentRow& r : rows) {
      if (r.variant == variant && r.suite == suite && r.row.mode == mode && r.row.status == "ok") {
        ms.push_back(r.row.planner_ms);
      }
    }
    return ms;
  };
  const std::vector<double> base = call_ms(baseline);
  const double base_median = base.empty() ? 0.0 : Quantile(base, 0.5);
  out << "Planner time per call (ms; each run's mean, over the runs):\n\n"
      << "| Variant | N | median | p90 | median / " << baseline
      << "'s |\n|---|---:|---:|---:|---:|\n";
  for (const std::string& variant : order) {
    const std::vector<double> ms = call_ms(variant);
    out << "| " << variant << " | " << ms.size() << " |";
    if (ms.empty()) {
      out << " - | - | - |\n";
      continue;
    }
    const double median = Quantile(ms, 0.5);
    char cells[96];
    std::snprintf(cells, sizeof(cells), " %.2f | %.2f | ", median, Quantile(ms, 0.9));
    out << cells;
    if (base_median > 0.0) {
      std::snprintf(cells, sizeof(cells), "%.2fx |\n", median / base_median);
      out << cells;
    } else {
      out << "- |\n";
    }
  }
}

// The score of each variant on the units of each scenario type, types in sorted order.
void ByTypeTable(std::ostream& out, const std::vector<ExperimentRow>& rows,
                 const std::vector<std::string>& order, const std::string& baseline,
                 const std::string& suite, const std::string& mode, const ReportOptions& options) {
  std::map<std::string, std::vector<ExperimentRow>> by_type;
  for (const ExperimentRow& r : rows) {
    if (r.suite == suite && r.row.mode == mode) by_type[r.row.scenario_type].push_back(r);
  }
  out << "Score by scenario type:\n\n| Variant |";
  for (const auto& [type, typed] : by_type) {
    std::set<std::string> units;
    for (const ExperimentRow& r : typed) units.insert(Unit(r));
    out << " " << type << " (" << units.size() << ") |";
  }
  out << "\n|---|";
  for (size_t k = 0; k < by_type.size(); ++k) out << "---:|";
  out << "\n";
  std::vector<UnitValues> base;  // the baseline's scores of each type, read once
  for (const auto& [type, typed] : by_type) {
    base.push_back(ValuesOf(typed, baseline, suite, mode, "score", options.failures));
  }
  for (const std::string& variant : order) {
    out << "| " << variant << " |";
    size_t t = 0;
    for (const auto& [type, typed] : by_type) {
      const UnitValues& b = base[t++];
      const UnitValues v = ValuesOf(typed, variant, suite, mode, "score", options.failures);
      if (v.values.empty()) {
        out << " missing |";
        continue;
      }
      out << " " << Cell(Scaled(BootstrapMean(v.values, options.bootstrap), 100.0), false);
      if (variant != baseline && !b.values.empty()) {
        out << ", " << Cell(PairedDelta(b, v, options.bootstrap), true);
      }
      out << " |";
    }
    out << "\n";
  }
}

}  // namespace

std::vector<std::pair<std::string, std::string>> ReportSuiteModes(
    const std::vector<ExperimentRow>& rows, const ReportOptions& options) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const ExperimentRow& r : rows) {
    const std::pair<std::string, std::string> key{r.suite, r.row.mode};
    if (std::find(out.begin(), out.end(), key) == out.end()) out.push_back(key);
  }
  std::stable_sort(out.begin(), out.end(), [&](const auto& a, const auto& b) {
    return std::make_pair(RankIn(options.suites, a.first), RankIn(options.modes, a.second)) <
           std::make_pair(RankIn(options.suites, b.first), RankIn(options.modes, b.second));
  });
  return out;
}

const char* FailurePolicyToString(FailurePolicy policy) {
  return policy == FailurePolicy::kExclude ? "exclude" : "zero";
}

FailurePolicy StringToFailurePolicy(const std::string& name) {
  if (name == "zero") return FailurePolicy::kCountAsZero;
  if (name == "exclude") return FailurePolicy::kExclude;
  throw std::invalid_argument("failure policy '" + name + "' is not zero or exclude");
}

UnitValues ValuesOf(const std::vector<ExperimentRow>& rows, const std::string& variant,
                    const std::string& suite, const std::string& mode, const std::string& column,
                    FailurePolicy failures) {
  std::map<std::string, double> by_unit;
  UnitValues out;
  for (const ExperimentRow& r : rows) {
    if (r.variant != variant || r.suite != suite || r.row.mode != mode) continue;
    const bool ok = r.row.status == "ok";
    if (!ok) ++out.failed;
    if (!ok && failures == FailurePolicy::kExclude) continue;
    by_unit[Unit(r)] = ok ? ColumnOf(r.row.scores, column) : 0.0;
  }
  for (const auto& [unit, value] : by_unit) {
    out.units.push_back(unit);
    out.values.push_back(value);
  }
  return out;
}

Interval PairedDelta(const UnitValues& baseline, const UnitValues& variant,
                     const BootstrapOptions& options) {
  std::vector<double> before, after;
  Shared(baseline, variant, &before, &after);
  if (before.empty()) throw std::invalid_argument("paired delta: the variants share no unit");
  return Scaled(PairedBootstrapDelta(before, after, options), 100.0);
}

std::string ExperimentReport(const std::vector<ExperimentRow>& rows,
                             const std::vector<std::string>& order, const std::string& baseline,
                             const ReportOptions& options) {
  if (std::find(order.begin(), order.end(), baseline) == order.end()) {
    throw std::invalid_argument("report: the baseline '" + baseline + "' is not a variant");
  }
  std::ostringstream out;
  if (options.overview) {
    OverviewTable(out, rows, order, baseline, false, options);
    out << "\n";
    OverviewTable(out, rows, order, baseline, true, options);
    out << "\n";
  }
  for (const auto& [suite, mode] : ReportSuiteModes(rows, options)) {
    out << "#### " << suite << " " << (mode == "nr" ? "NR" : "R")
        << " (failed runs: " << FailurePolicyToString(options.failures) << ")\n\n";
    ScoreTable(out, rows, order, baseline, suite, mode, options);
    out << "\n";
    MetricTable(out, rows, order, baseline, suite, mode, options);
    out << "\n";
    if (options.failure_counts) {
      FailureCountTable(out, rows, order, suite, mode, options);
      out << "\n";
    }
    if (options.by_type) {
      ByTypeTable(out, rows, order, baseline, suite, mode, options);
      out << "\n";
    }
    if (options.latency) {
      LatencyTable(out, rows, order, baseline, suite, mode);
      out << "\n";
    }
    if (!options.dependency.empty()) {
      DependencyTable(out, rows, suite, mode, options);
      out << "\n";
    }
  }
  if (!options.comparisons.empty()) {
    ComparisonTable(out, rows, options);
    out << "\n";
  }
  return out.str();
}

bool HasExperimentBlock(const std::string& text, const std::string& name) {
  return text.find("<!-- experiment: " + name + " -->\n") != std::string::npos;
}

std::string WithExperimentBlock(const std::string& text, const std::string& name,
                                const std::string& report, const std::string& doc) {
  const std::string open = "<!-- experiment: " + name + " -->\n";
  const std::string close = "<!-- /experiment: " + name + " -->";
  const size_t begin = text.find(open);
  const size_t end = begin == std::string::npos ? begin : text.find(close, begin);
  if (begin == std::string::npos || end == std::string::npos) {
    throw std::runtime_error(doc + ": no block '" + open.substr(0, open.size() - 1) + "' ... '" +
                             close + "'");
  }
  return text.substr(0, begin + open.size()) + report + text.substr(end);
}

}  // namespace g2dp
