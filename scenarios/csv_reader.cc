// CSV by header (see csv_reader.h).
#include "scenarios/csv_reader.h"

#include <cmath>
#include <cstdlib>

#include "scenarios/scenario_io.h"

namespace g2dp {
namespace interaction_internal {
namespace {

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) {
    if (!field.empty() && field.back() == '\r') field.pop_back();
    fields.push_back(field);
  }
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

}  // namespace

CsvReader::CsvReader(std::string path, const std::string& text)
    : path_(std::move(path)), in_(text) {
  std::string header;
  if (!std::getline(in_, header)) Fail(1, "is empty");
  const std::vector<std::string> names = SplitCsv(header);
  for (size_t i = 0; i < names.size(); ++i) {
    // A repeated name would leave fewer columns than header fields, and a row of that many
    // fields would pass the count check yet miss the later index (found by the fuzzer).
    if (!columns_.emplace(names[i], static_cast<int>(i)).second) {
      Fail(1, "names column '" + names[i] + "' twice");
    }
  }
}

void CsvReader::Require(const std::vector<std::string>& columns) const {
  for (const std::string& c : columns) {
    if (!Has(c)) Fail(1, "has no column '" + c + "'");
  }
}

bool CsvReader::Next() {
  std::string line;
  while (std::getline(in_, line)) {
    ++line_;
    if (line.find_first_not_of(" \r") == std::string::npos) continue;
    fields_ = SplitCsv(line);
    if (fields_.size() != columns_.size()) {
      Fail(line_, "has " + std::to_string(fields_.size()) + " fields, the header " +
                      std::to_string(columns_.size()));
    }
    return true;
  }
  return false;
}

double CsvReader::Number(const std::string& column) const {
  const std::string& text = Text(column);
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(value)) {
    Fail(line_, "column '" + column + "': not a finite number '" + text + "'");
  }
  return value;
}

void CsvReader::Fail(int line, const std::string& what) const {
  throw ScenarioFormatError(path_ + ":" + std::to_string(line) + ": " + what);
}

}  // namespace interaction_internal
}  // namespace g2dp
