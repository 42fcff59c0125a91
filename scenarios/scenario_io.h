// The versioned JSON scenario format: one file per scenario (.json, or .json.gz gzipped); a suite
// is a folder of such files or an index file (suite.json) listing them. The format is documented
// in docs/scenario_format.md.
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/scenario.h"

namespace g2dp {

// A scenario file that cannot be read: the message names the file, the field (JSON pointer) and
// the offending value.
class ScenarioFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

nlohmann::json ScenarioToJson(const Scenario& scenario);
// Throws ScenarioFormatError naming `source` and the field on any problem: missing fields, wrong
// types or lengths, NaN, non-monotonic time, unknown lane references, unknown version.
Scenario ScenarioFromJson(const nlohmann::json& json, const std::string& source);

// Writes atomically (temporary file, then rename); gzipped when the path ends in .gz.
void WriteScenario(const Scenario& scenario, const std::string& path);
Scenario ReadScenario(const std::string& path);

// The bytes of a file, inflated when it is gzip-compressed (plain files are read as they are).
// Throws ScenarioFormatError naming the path when it is missing, unreadable or corrupt gzip.
std::string ReadFileMaybeGzipped(const std::string& path);
// Writes `bytes` atomically (temporary file + rename), gzipped when the path ends in .gz.
void WriteFileAtomic(const std::string& path, const std::string& bytes);

// The scenario files of a suite: a folder (all *.json / *.json.gz, sorted) or an index file.
std::vector<std::string> ListSuiteFiles(const std::string& folder_or_index);
// A suite argument as the commands take it: `suite` itself when that path exists, else
// data/suites/<suite> (relative to the working directory) when that exists; otherwise throws
// std::invalid_argument naming both and how to generate the suite.
std::string ResolveSuitePath(const std::string& suite);
// Writes `index.json` in `folder` listing `files` (relative names) with the suite name and seed.
void WriteSuiteIndex(const std::string& folder, const std::string& suite_name, std::uint64_t seed,
                     const std::vector<std::string>& files);

}  // namespace g2dp
