// Experiment rows files (see experiment_rows.h).
#include "experiments/report/experiment_rows.h"

#include <zlib.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace g2dp {
namespace fs = std::filesystem;

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::vector<std::filesystem::path> RunFolderFiles(const std::string& dir, const std::string& stem,
                                                  const std::string& ending) {
  std::vector<std::filesystem::path> files;
  if (!std::filesystem::is_directory(dir)) return files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name == stem + ending || (name.rfind(stem + ".shard-", 0) == 0 && EndsWith(name, ending))) {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string ReadMaybeGzipped(const std::string& path) {
  if (!fs::exists(path)) return "";
  if (!EndsWith(path, ".gz")) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }
  gzFile file = gzopen(path.c_str(), "rb");
  if (file == nullptr) throw std::runtime_error(path + ": cannot open");
  std::string text;
  char buffer[1 << 16];
  int got = 0;
  while ((got = gzread(file, buffer, sizeof(buffer))) > 0) text.append(buffer, got);
  const bool failed = got < 0;
  gzclose(file);
  if (failed) throw std::runtime_error(path + ": corrupt gzip data");
  return text;
}

std::string ExperimentRow::Key() const {
  return variant + "|" + suite + "|" + row.mode + "|" + std::to_string(seed) + "|" +
         row.scenario_id;
}

std::string ExperimentCsvHeader() { return "variant,suite,seed," + CsvHeader(); }

std::string ExperimentCsvRow(const ExperimentRow& row) {
  return CsvQuote(row.variant) + "," + CsvQuote(row.suite) + "," + std::to_string(row.seed) + "," +
         CsvRow(row.row);
}

std::vector<ExperimentRow> ReadExperimentRows(const std::string& path, bool* torn) {
  if (torn != nullptr) *torn = false;
  const std::string text = ReadMaybeGzipped(path);
  std::vector<ExperimentRow> rows;
  size_t start = 0;
  int number = 0;
  while (start < text.size()) {
    const size_t end = text.find('\n', start);
    ++number;
    if (end == std::string::npos) {  // the writer died mid-line
      if (torn != nullptr) *torn = true;
      break;
    }
    const std::string line = text.substr(start, end - start);
    start = end + 1;
    if (number == 1) {
      if (line != ExperimentCsvHeader()) {
        throw std::runtime_error(path + ":1: not an experiment rows file (header differs)");
      }
      continue;
    }
    if (line.empty()) continue;
    const std::vector<std::string> f = SplitCsvLine(line);
    const std::string where = path + ":" + std::to_string(number);
    if (f.size() < 3) throw std::runtime_error(where + ": too few fields");
    ExperimentRow row;
    row.variant = f[0];
    row.suite = f[1];
    try {
      row.seed = std::stoi(f[2]);
    } catch (const std::exception&) {
      throw std::runtime_error(where + ": bad seed '" + f[2] + "'");
    }
    row.row = ParseResultFields(f, 3, where);
    rows.push_back(std::move(row));
  }
  return rows;
}

bool RepairTornLastLine(const std::string& path) {
  if (!fs::exists(path) || EndsWith(path, ".gz")) return false;
  const std::string text = ReadMaybeGzipped(path);
  if (text.empty() || text.back() == '\n') return false;
  const size_t last = text.rfind('\n');
  fs::resize_file(path, last == std::string::npos ? 0 : last + 1);
  return true;
}

std::vector<ExperimentRow> Deduplicated(std::vector<ExperimentRow> rows) {
  std::map<std::string, ExperimentRow> by_key;
  for (ExperimentRow& row : rows) {
    std::string key = row.Key();
    by_key[key] = std::move(row);
  }
  std::vector<ExperimentRow> out;
  out.reserve(by_key.size());
  for (auto& [key, row] : by_key) out.push_back(std::move(row));
  return out;
}

void WriteExperimentRows(const std::string& path, std::vector<ExperimentRow> rows) {
  rows = Deduplicated(std::move(rows));
  std::string text = ExperimentCsvHeader() + "\n";
  for (const ExperimentRow& row : rows) text += ExperimentCsvRow(row) + "\n";
  WriteMaybeGzipped(path, text);
}

void WriteMaybeGzipped(const std::string& path, const std::string& text) {
  const fs::path target(path);
  if (target.has_parent_path()) fs::create_directories(target.parent_path());
  const std::string temporary = path + ".tmp";
  if (EndsWith(path, ".gz")) {
    gzFile file = gzopen(temporary.c_str(), "wb9");
    if (file == nullptr) throw std::runtime_error(temporary + ": cannot write");
    const int wrote = gzwrite(file, text.data(), static_cast<unsigned>(text.size()));
    if (gzclose(file) != Z_OK || wrote != static_cast<int>(text.size())) {
      throw std::runtime_error(temporary + ": write failed");
    }
  } else {
    std::ofstream out(temporary, std::ios::binary);
    out << text;
    if (!out.flush()) throw std::runtime_error(temporary + ": write failed");
  }
  fs::rename(temporary, path);
}

}  // namespace g2dp
