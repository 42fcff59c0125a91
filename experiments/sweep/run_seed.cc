// Seeding a run folder from rows run elsewhere (see run_seed.h).
#include "experiments/sweep/run_seed.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "experiments/report/diagnostics_rows.h"
#include "experiments/sweep/experiment_runner.h"
#include "experiments/sweep/run_provenance.h"

namespace g2dp {
namespace {

namespace fs = std::filesystem;

const char* const kSelectorFields[] = {"variant", "suite", "mode", "seed", "scenario"};

std::string FieldOf(const ExperimentRow& row, const std::string& field) {
  if (field == "variant") return row.variant;
  if (field == "suite") return row.suite;
  if (field == "mode") return row.row.mode;
  if (field == "seed") return std::to_string(row.seed);
  return row.row.scenario_id;
}

// A run folder's rows.csv keeps its diagnostics and provenance in the folder; a committed
// <stem>.csv.gz keeps them beside it as <stem>.diagnostics.csv.gz and <stem>.provenance.json.
bool IsRunFolderRows(const std::string& source) {
  return fs::path(source).filename() == "rows.csv";
}

DiagnosticsByKey SourceDiagnostics(const std::string& source) {
  return IsRunFolderRows(source) ? ReadDiagnosticsDir(fs::path(source).parent_path().string())
                                 : ReadDiagnostics(DiagnosticsBeside(source));
}

std::string SourceProvenance(const std::string& source) {
  if (IsRunFolderRows(source)) return (fs::path(source).parent_path() / "provenance.json").string();
  return ProvenanceBeside(source);
}

// Appends `lines` to `path`, first writing `header` when the file is missing or empty.
void AppendLines(const std::string& path, const std::string& header,
                 const std::vector<std::string>& lines) {
  RepairTornLastLine(path);
  const bool fresh = !fs::exists(path) || fs::file_size(path) == 0;
  std::ofstream out(path, std::ios::app);
  if (fresh) out << header << "\n";
  for (const std::string& line : lines) out << line << "\n";
  if (!out) throw std::runtime_error("cannot write " + path);
}

// flock(2) on `path` for the object's life: shard processes started together seed rows.csv one
// after the other, so the second finds the first's rows there and copies none.
class FileLock {
 public:
  explicit FileLock(const std::string& path) : fd_(::open(path.c_str(), O_RDWR | O_CREAT, 0644)) {
    if (fd_ < 0 || ::flock(fd_, LOCK_EX) != 0) throw std::runtime_error("cannot lock " + path);
  }
  ~FileLock() {
    ::flock(fd_, LOCK_UN);
    ::close(fd_);
  }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_;
};

}  // namespace

RowSelector RowSelector::Parse(const std::string& text) {
  RowSelector selector;
  selector.text_ = text;
  std::stringstream parts(text);
  for (std::string part; std::getline(parts, part, ',');) {
    const size_t eq = part.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == part.size()) {
      throw std::invalid_argument("--rerun '" + text + "': '" + part +
                                  "' is not FIELD=VALUE (fields: variant, suite, mode, seed, "
                                  "scenario)");
    }
    const std::string field = part.substr(0, eq);
    bool known = false;
    for (const char* f : kSelectorFields) known = known || field == f;
    if (!known) {
      throw std::invalid_argument("--rerun '" + text + "': unknown field '" + field +
                                  "' (fields: variant, suite, mode, seed, scenario)");
    }
    selector.fields_.emplace_back(field, part.substr(eq + 1));
  }
  if (selector.fields_.empty()) throw std::invalid_argument("--rerun: empty selector");
  return selector;
}

bool RowSelector::Matches(const ExperimentRow& row) const {
  for (const auto& [field, value] : fields_) {
    if (FieldOf(row, field) != value) return false;
  }
  return true;
}

SeedSummary SeedRunFolder(const std::string& out_dir, const std::string& source,
                          const std::vector<RowSelector>& rerun, const RowBelongs& belongs) {
  if (!fs::exists(source)) {
    throw std::runtime_error("--resume-from: no rows file at " + source);
  }
  fs::create_directories(out_dir);
  const FileLock lock((fs::path(out_dir) / "seed.lock").string());
  const std::string rows_path = RowsPath(out_dir, Shard{});
  RepairTornLastLine(rows_path);
  std::set<std::string> present;  // in any rows file of the folder, the shards' included
  for (const fs::path& file : RunFolderFiles(out_dir, "rows", ".csv")) {
    for (const ExperimentRow& row : ReadExperimentRows(file.string())) present.insert(row.Key());
  }
  const DiagnosticsByKey diagnostics = SourceDiagnostics(source);

  SeedSummary summary;
  std::vector<std::string> rows, diagnostic_lines;
  for (ExperimentRow& row : ReadExperimentRows(source)) {
    bool selected = false;
    for (const RowSelector& s : rerun) selected = selected || s.Matches(row);
    if (belongs && !belongs(row)) {
      ++summary.foreign;
    } else if (selected) {
      ++summary.left_to_rerun;
    } else if (!present.insert(row.Key()).second) {
      ++summary.already_there;
    } else {
      const auto found = diagnostics.find(row.Key());
      if (found != diagnostics.end()) row.diagnostics = found->second;
      for (std::string& line : DiagnosticsCsvLines(row)) diagnostic_lines.push_back(line);
      rows.push_back(ExperimentCsvRow(row));
    }
  }
  // Diagnostics first: a reader that finds a row finds its diagnostics (as the runner writes).
  if (!diagnostic_lines.empty()) {
    AppendLines(DiagnosticsPath(out_dir, Shard{}), DiagnosticsCsvHeader(), diagnostic_lines);
  }
  AppendLines(rows_path, ExperimentCsvHeader(), rows);
  summary.copied = rows.size();
  const std::string provenance = (fs::path(out_dir) / "provenance.json").string();
  if (!fs::exists(provenance) && fs::exists(SourceProvenance(source))) {
    fs::copy_file(SourceProvenance(source), provenance);
    summary.provenance_copied = true;
  }
  return summary;
}

}  // namespace g2dp
