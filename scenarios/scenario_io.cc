// Scenario files (plain or gzipped JSON, atomic writes) and suites (see scenario_io.h).
#include "scenarios/scenario_io.h"

#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace g2dp {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool IsGzipPath(const std::string& path) { return EndsWith(path, ".gz"); }

}  // namespace

// zlib reads plain files transparently.
std::string ReadFileMaybeGzipped(const std::string& path) {
  if (!fs::is_regular_file(path)) throw ScenarioFormatError(path + ": no such file");
  gzFile file = gzopen(path.c_str(), "rb");
  if (file == nullptr) throw ScenarioFormatError(path + ": cannot open");
  std::string bytes;
  char buffer[1 << 16];
  int n = 0;
  while ((n = gzread(file, buffer, sizeof(buffer))) > 0) bytes.append(buffer, n);
  int error = Z_OK;
  const std::string message = n < 0 ? gzerror(file, &error) : "";
  const int close_status = gzclose(file);
  if (n < 0 || close_status != Z_OK) {
    throw ScenarioFormatError(path + ": corrupt or truncated gzip data" +
                              (message.empty() ? "" : " (" + message + ")"));
  }
  return bytes;
}

// Through a temporary file in the same folder and a rename, so a reader sees either the old or the
// new file, never a partial one.
void WriteFileAtomic(const std::string& path, const std::string& bytes) {
  static std::atomic<int> counter{0};
  const fs::path target(path);
  if (target.has_parent_path()) fs::create_directories(target.parent_path());
  const std::string temp =
      path + ".tmp." + std::to_string(getpid()) + "." + std::to_string(counter++);
  bool ok = false;
  if (IsGzipPath(path)) {
    gzFile file = gzopen(temp.c_str(), "wb6");
    if (file != nullptr) {
      ok = bytes.empty() || gzwrite(file, bytes.data(), static_cast<unsigned>(bytes.size())) > 0;
      ok = (gzclose(file) == Z_OK) && ok;
    }
  } else {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    ok = static_cast<bool>(out);
  }
  std::error_code ec;
  if (ok) fs::rename(temp, path, ec);
  if (!ok || ec) {
    fs::remove(temp, ec);
    throw ScenarioFormatError(path + ": cannot write the file");
  }
}

namespace {

json ParseJson(const std::string& bytes, const std::string& path) {
  try {
    return json::parse(bytes);
  } catch (const json::parse_error& e) {
    throw ScenarioFormatError(path + ": malformed JSON at byte " + std::to_string(e.byte) + ": " +
                              e.what());
  } catch (const json::exception& e) {  // e.g. a number too large for a double
    throw ScenarioFormatError(path + ": malformed JSON: " + e.what());
  }
}

bool IsScenarioFileName(const std::string& name) {
  return (EndsWith(name, ".json") || EndsWith(name, ".json.gz")) && name != "index.json";
}

std::vector<std::string> ReadIndexFiles(const std::string& index_path, const json& index) {
  if (!index.contains("files") || !index["files"].is_array()) {
    throw ScenarioFormatError(index_path + ": field '/files' must be an array of file names");
  }
  const fs::path folder = fs::path(index_path).parent_path();
  std::vector<std::string> files;
  for (size_t i = 0; i < index["files"].size(); ++i) {
    const json& name = index["files"][i];
    if (!name.is_string() || name.get<std::string>().empty()) {
      throw ScenarioFormatError(index_path + ": field '/files/" + std::to_string(i) +
                                "' must be a file name (value: " + name.dump() + ")");
    }
    const fs::path file(name.get<std::string>());
    files.push_back(file.is_absolute() ? file.string() : (folder / file).string());
  }
  return files;
}

}  // namespace

void WriteScenario(const Scenario& scenario, const std::string& path) {
  // Serialise first: a scenario that cannot be written leaves any existing file untouched.
  const std::string bytes = ScenarioToJson(scenario).dump() + "\n";
  WriteFileAtomic(path, bytes);
}

Scenario ReadScenario(const std::string& path) {
  return ScenarioFromJson(ParseJson(ReadFileMaybeGzipped(path), path), path);
}

std::string ResolveSuitePath(const std::string& suite) {
  if (fs::exists(suite)) return suite;
  const std::string named = "data/suites/" + suite;
  if (fs::exists(named)) return named;
  throw std::invalid_argument("suite '" + suite + "' is neither a path nor a folder " + named +
                              " (generate it with `g2dp scenarios generate --suite " + suite +
                              "`)");
}

std::vector<std::string> ListSuiteFiles(const std::string& folder_or_index) {
  const fs::path path(folder_or_index);
  if (fs::is_directory(path)) {
    if (fs::is_regular_file(path / "index.json")) {
      return ListSuiteFiles((path / "index.json").string());
    }
    std::vector<std::string> files;
    for (const fs::directory_entry& entry : fs::directory_iterator(path)) {
      if (entry.is_regular_file() && IsScenarioFileName(entry.path().filename().string())) {
        files.push_back(entry.path().string());
      }
    }
    std::sort(files.begin(), files.end());
    return files;
  }
  if (!fs::is_regular_file(path)) {
    throw ScenarioFormatError(folder_or_index + ": no such suite folder, index or scenario file");
  }
  const json content = ParseJson(ReadFileMaybeGzipped(folder_or_index), folder_or_index);
  if (content.is_object() && content.contains("files")) {
    return ReadIndexFiles(folder_or_index, content);
  }
  return {folder_or_index};  // a single scenario file is a suite of one
}

void WriteSuiteIndex(const std::string& folder, const std::string& suite_name, std::uint64_t seed,
                     const std::vector<std::string>& files) {
  const json index{{"format_version", Scenario::kFormatVersion},
                   {"suite", suite_name},
                   {"seed", seed},
                   {"files", files}};
  WriteFileAtomic((fs::path(folder) / "index.json").string(), index.dump(2) + "\n");
}

}  // namespace g2dp
