// The diagnostics table (see diagnostics_report.h).
#include "experiments/report/diagnostics_report.h"

#include <cstdio>
#include <set>
#include <sstream>

namespace g2dp {
namespace {

std::string Fixed(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.4f", value);
  return buffer;
}

// The diagnostics of one variant's rows of a suite and mode, by scenario id.
using UnitDiagnostics = std::map<std::string, const std::map<std::string, double>*>;
UnitDiagnostics VariantDiagnostics(const std::vector<ExperimentRow>& rows,
                                   const DiagnosticsByKey& diagnostics, const std::string& variant,
                                   const std::string& suite, const std::string& mode) {
  UnitDiagnostics out;
  for (const ExperimentRow& row : rows) {
    if (row.variant != variant || row.suite != suite || row.row.mode != mode) continue;
    const auto it = diagnostics.find(row.Key());
    if (it != diagnostics.end()) out[row.row.scenario_id] = &it->second;
  }
  return out;
}

std::string DeltaText(const Interval& delta) {
  char buffer[96];
  std::snprintf(buffer, sizeof(buffer), " (%+.4f [%+.4f, %+.4f]%s)", delta.estimate, delta.low,
                delta.high, delta.ExcludesZero() ? " *" : "");
  return buffer;
}

// Paired values of `a_name` in `a` and `b_name` in `b` over the scenarios that have both.
void Paired(const UnitDiagnostics& a, const std::string& a_name, const UnitDiagnostics& b,
            const std::string& b_name, std::vector<double>* from, std::vector<double>* to) {
  for (const auto& [scenario, unit] : b) {
    const auto other = a.find(scenario);
    if (other == a.end()) continue;
    const auto x = other->second->find(a_name), y = unit->find(b_name);
    if (x == other->second->end() || y == unit->end()) continue;
    from->push_back(x->second);
    to->push_back(y->second);
  }
}

// The cell of `name` for one variant: its mean; for *_after the paired change from *_before, for
// other diagnostics but the call count the paired change from the baseline variant (`baseline`
// null: none).
std::string Cell(const UnitDiagnostics& units, const UnitDiagnostics* baseline,
                 const std::string& name, const BootstrapOptions& bootstrap) {
  std::vector<double> values;
  for (const auto& [scenario, unit] : units) {
    const auto it = unit->find(name);
    if (it != unit->end()) values.push_back(it->second);
  }
  if (values.empty()) return "-";
  double sum = 0.0;
  for (double v : values) sum += v;
  std::string cell = Fixed(sum / values.size());
  std::vector<double> from, to;
  if (EndsWith(name, "_after")) {
    Paired(units, name.substr(0, name.size() - 6) + "_before", units, name, &from, &to);
  } else if (baseline != nullptr && !EndsWith(name, "_before") && name != "calls") {
    Paired(*baseline, name, units, name, &from, &to);
  }
  if (!from.empty()) cell += DeltaText(PairedBootstrapDelta(from, to, bootstrap));
  return cell;
}

}  // namespace

std::string DiagnosticsReport(const std::vector<ExperimentRow>& rows,
                              const DiagnosticsByKey& diagnostics,
                              const std::vector<std::string>& order, const ReportOptions& options,
                              const std::string& baseline) {
  std::vector<ExperimentRow> with_diagnostics;
  std::set<std::string> names;
  for (const ExperimentRow& row : rows) {
    const auto it = diagnostics.find(row.Key());
    if (it == diagnostics.end()) continue;
    with_diagnostics.push_back(row);
    for (const auto& entry : it->second) names.insert(entry.first);
  }
  std::ostringstream out;
  for (const auto& [suite, mode] : ReportSuiteModes(with_diagnostics, options)) {
    const UnitDiagnostics base = VariantDiagnostics(rows, diagnostics, baseline, suite, mode);
    out << "#### " << suite << " " << (mode == "nr" ? "NR" : "R")
        << (base.empty() ? ": open-loop diagnostics" : ": diagnostics")
        << " (mean per scenario; *_after: paired change from *_before"
        << (base.empty() ? "" : "; others: paired change from " + baseline) << ")\n\n"
        << "| diagnostic |";
    for (const std::string& v : order) out << " " << v << " |";
    out << "\n|---|";
    for (size_t i = 0; i < order.size(); ++i) out << "---:|";
    out << "\n";
    for (const std::string& name : names) {
      out << "| " << name << " |";
      for (const std::string& v : order) {
        const bool paired = v != baseline && !base.empty();
        out << " "
            << Cell(VariantDiagnostics(rows, diagnostics, v, suite, mode), paired ? &base : nullptr,
                    name, options.bootstrap)
            << " |";
      }
      out << "\n";
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace g2dp
