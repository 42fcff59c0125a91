// Internal to the INTERACTION-format importer: a CSV file read by header name whose errors name
// the file, the line and the column.
//
// Rules: the first line is the header (a name given twice is an error); blank lines are skipped;
// every other line must have as many fields as the header; a trailing '\r' is dropped. Line
// numbers are 1-based and count every line of the file.
#pragma once

#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace g2dp {
namespace interaction_internal {

class CsvReader {
 public:
  // `text` is the whole file; `path` names it in errors. Throws ScenarioFormatError on an empty
  // file or a repeated column name.
  CsvReader(std::string path, const std::string& text);

  bool Has(const std::string& column) const { return columns_.count(column) > 0; }
  // Throws "<path>:1: has no column '<c>'" for the first missing one.
  void Require(const std::vector<std::string>& columns) const;
  // Advances to the next non-blank line; false at the end. Throws on a wrong field count.
  bool Next();
  const std::string& Text(const std::string& column) const { return fields_[columns_.at(column)]; }
  // The field as a finite number (the whole field must parse).
  double Number(const std::string& column) const;
  // Throws ScenarioFormatError "<path>:<line>: <what>".
  [[noreturn]] void Fail(int line, const std::string& what) const;
  int line() const { return line_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::istringstream in_;
  std::map<std::string, int> columns_;
  std::vector<std::string> fields_;
  int line_ = 1;
};

}  // namespace interaction_internal
}  // namespace g2dp
