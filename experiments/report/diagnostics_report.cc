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

// The diagnostics of one variant's rows of a suite and mode.
std::vector<const std::map<std::string, double>*> VariantDiagnostics(
    const std::vector<ExperimentRow>& rows, const DiagnosticsByKey& diagnostics,
    const std::string& variant, const std::string& suite, const std::string& mode) {
  std::vector<const std::map<std::string, double>*> out;
  for (const ExperimentRow& row : rows) {
    if (row.variant != variant || row.suite != suite || row.row.mode != mode) continue;
    const auto it = diagnostics.find(row.Key());
    if (it != diagnostics.end()) out.push_back(&it->second);
  }
  return out;
}

// The cell of `name` for one variant: its mean, and for *_after the paired change from *_before.
std::string Cell(const std::vector<const std::map<std::string, double>*>& units,
                 const std::string& name, const BootstrapOptions& bootstrap) {
  std::vector<double> values, before, after;
  const bool is_after = EndsWith(name, "_after");
  const std::string before_name = is_after ? name.substr(0, name.size() - 6) + "_before" : "";
  for (const auto* unit : units) {
    const auto it = unit->find(name);
    if (it == unit->end()) continue;
    values.push_back(it->second);
    const auto b = is_after ? unit->find(before_name) : unit->end();
    if (b != unit->end()) {
      before.push_back(b->second);
      after.push_back(it->second);
    }
  }
  if (values.empty()) return "-";
  double sum = 0.0;
  for (double v : values) sum += v;
  std::string cell = Fixed(sum / values.size());
  if (!before.empty()) {
    const Interval delta = PairedBootstrapDelta(before, after, bootstrap);
    char buffer[96];
    std::snprintf(buffer, sizeof(buffer), " (%+.4f [%+.4f, %+.4f]%s)", delta.estimate, delta.low,
                  delta.high, delta.ExcludesZero() ? " *" : "");
    cell += buffer;
  }
  return cell;
}

}  // namespace

std::string DiagnosticsReport(const std::vector<ExperimentRow>& rows,
                              const DiagnosticsByKey& diagnostics,
                              const std::vector<std::string>& order,
                              const BootstrapOptions& bootstrap) {
  std::set<std::pair<std::string, std::string>> suite_modes;
  std::set<std::string> names;
  for (const ExperimentRow& row : rows) {
    const auto it = diagnostics.find(row.Key());
    if (it == diagnostics.end()) continue;
    suite_modes.insert({row.suite, row.row.mode});
    for (const auto& entry : it->second) names.insert(entry.first);
  }
  std::ostringstream out;
  for (const auto& [suite, mode] : suite_modes) {
    out << "#### " << suite << " " << (mode == "nr" ? "NR" : "R")
        << ": open-loop diagnostics (mean per scenario; *_after: paired change from *_before)\n\n"
        << "| diagnostic |";
    for (const std::string& v : order) out << " " << v << " |";
    out << "\n|---|";
    for (size_t i = 0; i < order.size(); ++i) out << "---:|";
    out << "\n";
    for (const std::string& name : names) {
      out << "| " << name << " |";
      for (const std::string& v : order) {
        out << " " << Cell(VariantDiagnostics(rows, diagnostics, v, suite, mode), name, bootstrap)
            << " |";
      }
      out << "\n";
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace g2dp
