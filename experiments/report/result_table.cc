// Result CSV and Markdown tables (see result_table.h).
#include "experiments/report/result_table.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace g2dp {
namespace {

// The CSV's metric columns: the score, the eight metrics (averaged into the tables), details.
const std::vector<MetricField>& Columns() {
  static const std::vector<MetricField> columns = [] {
    std::vector<MetricField> c = {{"score", &MetricScores::score}};
    c.insert(c.end(), kMetricFields.begin(), kMetricFields.end());
    c.insert(c.end(), {{"min_ttc", &MetricScores::min_ttc},
                       {"ego_progress", &MetricScores::ego_progress},
                       {"expert_progress", &MetricScores::expert_progress},
                       {"max_backward", &MetricScores::max_backward},
                       {"max_overspeed", &MetricScores::max_overspeed}});
    return c;
  }();
  return columns;
}
constexpr int kAveraged = 1 + kMetricFields.size();  // score and metrics, in the tables

std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return out + "\"";
}

std::string Number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream out;
  out << std::setprecision(10) << v;
  return out.str();
}

double ParseNumber(const std::string& s) {
  if (s == "inf") return std::numeric_limits<double>::infinity();
  if (s == "-inf") return -std::numeric_limits<double>::infinity();
  size_t used = 0;
  const double v = std::stod(s, &used);
  if (used != s.size()) throw std::invalid_argument(s);
  return v;
}

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(field);
      field.clear();
    } else {
      field += c;
    }
  }
  fields.push_back(field);
  return fields;
}

std::string Fixed(double v) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2) << v;
  return out.str();
}

}  // namespace

std::string CsvHeader() {
  std::string h = "scenario_id,scenario_type,mode,planner,status,error";
  for (const MetricField& c : Columns()) h += std::string(",") + c.name;
  return h + ",collisions,at_fault_collisions,comfort_violation,planner_ms,wall_s";
}

std::string CsvRow(const ResultRow& r) {
  std::string line = Quote(r.scenario_id) + "," + Quote(r.scenario_type) + "," + r.mode + "," +
                     Quote(r.planner) + "," + r.status + "," + Quote(r.error);
  for (const MetricField& c : Columns()) line += "," + Number(r.scores.*c.value);
  line += "," + std::to_string(r.scores.collisions) + "," +
          std::to_string(r.scores.at_fault_collisions) + "," + Quote(r.scores.comfort_violation) +
          "," + Number(r.planner_ms) + "," + Number(r.wall_s);
  return line;
}

std::vector<std::string> SplitCsvLine(const std::string& line) { return SplitCsv(line); }

std::string CsvQuote(const std::string& text) { return Quote(text); }

size_t CsvColumns() {
  static const size_t columns = SplitCsv(CsvHeader()).size();
  return columns;
}

ResultRow ParseResultFields(const std::vector<std::string>& f, size_t offset,
                            const std::string& where) {
  if (f.size() != offset + CsvColumns()) {
    throw std::runtime_error(where + ": expected " + std::to_string(offset + CsvColumns()) +
                             " fields, got " + std::to_string(f.size()));
  }
  ResultRow r;
  r.scenario_id = f[offset + 0];
  r.scenario_type = f[offset + 1];
  r.mode = f[offset + 2];
  r.planner = f[offset + 3];
  r.status = f[offset + 4];
  r.error = f[offset + 5];
  try {
    size_t k = offset + 6;
    for (const MetricField& c : Columns()) r.scores.*c.value = ParseNumber(f[k++]);
    r.scores.collisions = std::stoi(f[k++]);
    r.scores.at_fault_collisions = std::stoi(f[k++]);
    r.scores.comfort_violation = f[k++];
    r.planner_ms = ParseNumber(f[k++]);
    r.wall_s = ParseNumber(f[k++]);
  } catch (const std::exception& e) {
    throw std::runtime_error(where + ": bad number (" + e.what() + ")");
  }
  return r;
}

std::vector<ResultRow> ReadResultCsv(const std::string& path) {
  std::vector<ResultRow> rows;
  std::ifstream in(path);
  if (!in) return rows;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (number == 1 || line.empty()) continue;
    rows.push_back(ParseResultFields(SplitCsv(line), 0, path + ":" + std::to_string(number)));
  }
  return rows;
}

Aggregate AggregateRows(const std::vector<ResultRow>& rows) {
  Aggregate a;
  for (const ResultRow& r : rows) {
    ++a.scenarios;
    const bool ok = r.status == "ok";
    if (!ok) ++a.failed;
    for (int k = 0; k < kAveraged; ++k) {
      a.metrics[Columns()[k].name] += ok ? r.scores.*Columns()[k].value : 0.0;
    }
  }
  if (a.scenarios == 0) return a;
  for (auto& [name, value] : a.metrics) value = 100.0 * value / a.scenarios;
  a.score = a.metrics["score"];
  return a;
}

std::map<std::string, std::map<std::string, std::vector<ResultRow>>> GroupByPlannerMode(
    const std::vector<ResultRow>& rows) {
  std::map<std::string, std::map<std::string, std::vector<ResultRow>>> groups;
  for (const ResultRow& r : rows) groups[r.planner][r.mode].push_back(r);
  return groups;
}

std::string MarkdownScoreTable(const std::vector<ResultRow>& rows, const std::string& suite) {
  std::ostringstream out;
  out << "| Planner | " << suite << " NR | " << suite << " R |\n|---|---:|---:|\n";
  for (const auto& [planner, modes] : GroupByPlannerMode(rows)) {
    out << "| " << planner;
    for (const char* mode : {"nr", "r"}) {
      const auto it = modes.find(mode);
      out << " | " << (it == modes.end() ? "-" : Fixed(AggregateRows(it->second).score));
    }
    out << " |\n";
  }
  return out.str();
}

std::string MarkdownBreakdown(const std::vector<ResultRow>& rows) {
  std::ostringstream out;
  for (const auto& [planner, modes] : GroupByPlannerMode(rows)) {
    for (const auto& [mode, group] : modes) {
      const Aggregate all = AggregateRows(group);
      out << "\n### " << planner << " (" << mode << "): " << Fixed(all.score) << " over "
          << all.scenarios << " scenarios"
          << (all.failed ? ", " + std::to_string(all.failed) + " failed" : "")
          << "\n\n| Type | N |";
      for (int k = 0; k < kAveraged; ++k) out << " " << Columns()[k].name << " |";
      out << "\n|---|---:|";
      for (int k = 0; k < kAveraged; ++k) out << "---:|";
      out << "\n";
      std::map<std::string, std::vector<ResultRow>> by_type;
      for (const ResultRow& r : group) by_type[r.scenario_type].push_back(r);
      by_type["(all)"] = group;
      for (const auto& [type, typed] : by_type) {
        const Aggregate a = AggregateRows(typed);
        out << "| " << type << " | " << a.scenarios << " |";
        for (int k = 0; k < kAveraged; ++k)
          out << " " << Fixed(a.metrics.at(Columns()[k].name)) << " |";
        out << "\n";
      }
    }
  }
  return out.str();
}

}  // namespace g2dp
