// The long-format diagnostics file (see diagnostics_rows.h).
#include "experiments/report/diagnostics_rows.h"

#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace g2dp {
namespace {

std::string Number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.9g", value);
  return buffer;
}

}  // namespace

std::string DiagnosticsCsvHeader() { return "variant,suite,mode,seed,scenario,name,value"; }

std::vector<std::string> DiagnosticsCsvLines(const ExperimentRow& row) {
  std::vector<std::string> lines;
  const std::string key = CsvQuote(row.variant) + "," + CsvQuote(row.suite) + "," +
                          CsvQuote(row.row.mode) + "," + std::to_string(row.seed) + "," +
                          CsvQuote(row.row.scenario_id) + ",";
  for (const auto& [name, value] : row.diagnostics) {
    lines.push_back(key + CsvQuote(name) + "," + Number(value));
  }
  return lines;
}

DiagnosticsByKey ReadDiagnostics(const std::string& path) {
  const std::string text = ReadMaybeGzipped(path);
  DiagnosticsByKey out;
  size_t start = 0;
  int number = 0;
  while (start < text.size()) {
    const size_t end = text.find('\n', start);
    ++number;
    if (end == std::string::npos) break;  // torn by a kill
    const std::string line = text.substr(start, end - start);
    start = end + 1;
    const std::string where = path + ":" + std::to_string(number);
    if (number == 1) {
      if (line != DiagnosticsCsvHeader()) {
        throw std::runtime_error(where + ": not a diagnostics file (header differs)");
      }
      continue;
    }
    if (line.empty()) continue;
    const std::vector<std::string> f = SplitCsvLine(line);
    if (f.size() != 7) {
      throw std::runtime_error(where + ": expected 7 fields, got " + std::to_string(f.size()));
    }
    ExperimentRow row;
    row.variant = f[0];
    row.suite = f[1];
    row.row.mode = f[2];
    row.row.scenario_id = f[4];
    try {
      row.seed = std::stoi(f[3]);
      out[row.Key()][f[5]] = std::stod(f[6]);
    } catch (const std::exception&) {
      throw std::runtime_error(where + ": bad seed '" + f[3] + "' or value '" + f[6] + "'");
    }
  }
  return out;
}

std::vector<std::filesystem::path> DiagnosticsFiles(const std::string& dir) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  if (fs::is_directory(dir)) {
    for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("diagnostics", 0) == 0 &&
          (EndsWith(name, ".csv") || EndsWith(name, ".csv.gz"))) {
        files.push_back(entry.path());
      }
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

DiagnosticsByKey ReadDiagnosticsDir(const std::string& dir) {
  DiagnosticsByKey out;
  for (const std::filesystem::path& file : DiagnosticsFiles(dir)) {
    for (auto& [key, values] : ReadDiagnostics(file.string())) {
      for (auto& [name, value] : values) out[key][name] = value;
    }
  }
  return out;
}

size_t MergeDiagnosticsFiles(const std::string& dir, const std::string& out) {
  std::string text = DiagnosticsCsvHeader() + "\n";
  size_t lines = 0;
  for (const std::filesystem::path& file : DiagnosticsFiles(dir)) {
    ReadDiagnostics(file.string());  // validates; throws naming file and line
    const std::string body = ReadMaybeGzipped(file.string());
    size_t start = body.find('\n') + 1;  // after the header
    for (size_t end; start > 0 && (end = body.find('\n', start)) != std::string::npos;
         start = end + 1) {
      if (end == start) continue;
      text += body.substr(start, end - start + 1);
      ++lines;
    }
  }
  if (lines == 0) return 0;
  WriteMaybeGzipped(out, text);
  return lines;
}

std::string DiagnosticsBeside(const std::string& rows_path) {
  for (const char* ending : {".csv.gz", ".csv"}) {
    if (EndsWith(rows_path, ending)) {
      const std::string stem = rows_path.substr(0, rows_path.size() - std::string(ending).size());
      return stem + ".diagnostics" + ending;
    }
  }
  return rows_path + ".diagnostics.csv.gz";
}

}  // namespace g2dp
