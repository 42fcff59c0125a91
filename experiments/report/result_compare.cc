// Ablation tables (see result_compare.h).
#include "experiments/report/result_compare.h"

#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "evaluation/metrics.h"

namespace g2dp {
namespace {

// The score, then the eight metrics.
const std::vector<const char*>& Columns() {
  static const std::vector<const char*> columns = [] {
    std::vector<const char*> c = {"score"};
    for (const MetricField& m : kMetricFields) c.push_back(m.name);
    return c;
  }();
  return columns;
}

std::string Format(const char* pattern, double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), pattern, value);
  return buffer;
}

// Scenario ids that every variant has for `mode`.
std::set<std::string> SharedIds(const std::vector<NamedRows>& variants, const std::string& mode) {
  std::map<std::string, size_t> count;
  for (const NamedRows& v : variants) {
    std::set<std::string> ids;
    for (const ResultRow& r : v.rows) {
      if (r.mode == mode) ids.insert(r.scenario_id);
    }
    for (const std::string& id : ids) ++count[id];
  }
  std::set<std::string> shared;
  for (const auto& [id, n] : count) {
    if (n == variants.size()) shared.insert(id);
  }
  return shared;
}

Aggregate AggregateShared(const NamedRows& v, const std::string& mode,
                          const std::set<std::string>& ids) {
  std::vector<ResultRow> rows;
  for (const ResultRow& r : v.rows) {
    if (r.mode == mode && ids.count(r.scenario_id)) rows.push_back(r);
  }
  return AggregateRows(rows);
}

}  // namespace

std::string MarkdownComparisonTable(const std::vector<NamedRows>& variants,
                                    const std::string& mode) {
  if (variants.empty()) throw std::invalid_argument("comparison table: no variants");
  const std::set<std::string> ids = SharedIds(variants, mode);
  if (ids.empty()) {
    throw std::invalid_argument("comparison table: the variants share no scenario in mode '" +
                                mode + "'");
  }
  std::ostringstream out;
  out << "| Variant (" << mode << ") | N |";
  for (const char* c : Columns()) out << " " << c << " |";
  out << "\n|---|---:|";
  for (size_t k = 0; k < Columns().size(); ++k) out << "---:|";
  out << "\n";
  const Aggregate base = AggregateShared(variants.front(), mode, ids);
  for (size_t i = 0; i < variants.size(); ++i) {
    const Aggregate a = i == 0 ? base : AggregateShared(variants[i], mode, ids);
    out << "| " << variants[i].label << " | " << a.scenarios << " |";
    for (const char* c : Columns()) {
      const double value = a.metrics.at(c);
      out << " " << Format("%.2f", value);
      if (i > 0) out << " (" << Format("%+.2f", value - base.metrics.at(c)) << ")";
      out << " |";
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace g2dp
