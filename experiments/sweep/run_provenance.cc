// Experiment provenance with the history of the builds that ran its rows (see run_provenance.h).
#include "experiments/sweep/run_provenance.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>
#include <vector>

#include "core/provenance.h"
#include "core/rng.h"
#include "experiments/report/experiment_rows.h"

namespace g2dp {
namespace {

namespace fs = std::filesystem;

std::string Hex(std::uint64_t value) {
  char buffer[17];
  std::snprintf(buffer, sizeof(buffer), "%016llx", static_cast<unsigned long long>(value));
  return buffer;
}

// checkpoints/*/model.pt, and the files that the variants' checkpoint overrides name.
nlohmann::json CheckpointHashes(const Experiment& experiment) {
  nlohmann::json out = nlohmann::json::object();
  auto add = [&out](fs::path path) {
    if (fs::is_directory(path)) path /= "model.pt";
    if (fs::is_regular_file(path)) out[path.string()] = FileHash(path.string());
  };
  if (fs::is_directory("checkpoints")) {
    for (const fs::directory_entry& entry : fs::directory_iterator("checkpoints"))
      add(entry.path());
  }
  for (const ExperimentVariant& v : experiment.variants) {
    for (const std::string& override : v.overrides) {
      const size_t eq = override.find('=');
      if (eq != std::string::npos && EndsWith(override.substr(0, eq), "checkpoint")) {
        add(override.substr(eq + 1));
      }
    }
  }
  return out;
}

nlohmann::json RunEntry(const std::string& command_line, size_t jobs_run) {
  nlohmann::json entry = ProvenanceJson(CurrentProvenance(command_line), "");
  entry.erase("config");
  entry["jobs_run"] = jobs_run;
  return entry;
}

}  // namespace

std::string FileHash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot be read to hash it");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return Hex(HashString(bytes));
}

nlohmann::json ExperimentProvenance(const Experiment& experiment, const std::string& resolved_yaml,
                                    size_t jobs_run, const nlohmann::json& previous) {
  nlohmann::json runs = nlohmann::json::array();
  if (previous.is_object()) {
    if (previous.contains("runs") && previous["runs"].is_array()) {
      runs = previous["runs"];
    } else if (previous.contains("git_revision")) {  // written before the history was kept
      nlohmann::json entry = previous;
      entry.erase("config");
      runs.push_back(entry);
    }
  }
  const std::string config_hash = Hex(HashString(resolved_yaml));
  if (jobs_run > 0 || runs.empty()) {
    runs.push_back(RunEntry("g2dp experiment run " + experiment.source, jobs_run));
    runs.back()["config_hash"] = config_hash;
  }
  nlohmann::json out = runs.back();
  out.erase("jobs_run");
  out["config"] = resolved_yaml;
  out["config_hash"] = config_hash;
  out["checkpoints"] = CheckpointHashes(experiment);
  out["runs"] = runs;
  return out;
}

std::string ProvenanceBeside(const std::string& rows_path) {
  for (const char* ending : {".csv.gz", ".csv"}) {
    if (EndsWith(rows_path, ending)) {
      return rows_path.substr(0, rows_path.size() - std::string(ending).size()) +
             ".provenance.json";
    }
  }
  return rows_path + ".provenance.json";
}

nlohmann::json MergedProvenance(const std::string& run_dir) {
  // provenance.json before provenance.shard-*.json
  const std::vector<fs::path> files = RunFolderFiles(run_dir, "provenance", ".json");
  if (files.empty()) return nullptr;
  std::map<std::string, nlohmann::json> by_file;
  nlohmann::json runs = nlohmann::json::array();
  for (const fs::path& file : files) {
    std::ifstream in(file);
    const nlohmann::json provenance = nlohmann::json::parse(in, nullptr, false);
    if (!provenance.is_object()) throw std::runtime_error(file.string() + ": not a JSON object");
    by_file[file.filename().string()] = provenance;
    for (nlohmann::json run : provenance.value("runs", nlohmann::json::array())) {
      run["provenance_file"] = file.filename().string();  // dropped below when there is one file
      runs.push_back(run);
    }
  }
  std::stable_sort(runs.begin(), runs.end(), [](const nlohmann::json& a, const nlohmann::json& b) {
    return a.value("timestamp", "") < b.value("timestamp", "");
  });
  // The newest run's file gives the config and checkpoints: the experiment as it is now.
  const nlohmann::json& newest =
      runs.empty() ? by_file.begin()->second : by_file[runs.back()["provenance_file"]];
  nlohmann::json out = runs.empty() ? newest : runs.back();
  out.erase("jobs_run");
  out.erase("provenance_file");
  for (const char* key : {"config", "config_hash", "checkpoints"}) {
    if (newest.contains(key)) out[key] = newest[key];
  }
  if (files.size() == 1) {
    for (nlohmann::json& run : runs) run.erase("provenance_file");
  }
  out["runs"] = runs;
  return out;
}

}  // namespace g2dp
