// Internal to the scenario reader: a JSON value together with the file it came from and its JSON
// pointer, so that every error names "<file>: field '/agents/3/length' ... (value: -1)".
#pragma once

#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>

#include "core/geometry.h"
#include "scenarios/scenario_io.h"

namespace g2dp {
namespace scenario_io_internal {

using nlohmann::json;

// A short rendering of a JSON value for error messages (at most ~60 characters).
std::string ShortDump(const json& value);

class Field {
 public:
  Field(const json& value, const std::string& source, std::string path)
      : value_(&value), source_(&source), path_(std::move(path)) {}

  const json& value() const { return *value_; }
  const std::string& path() const { return path_; }
  const std::string& source() const { return *source_; }

  // Throws ScenarioFormatError "<source>: field '<path>' <what> (value: <dump>)".
  [[noreturn]] void Fail(const std::string& what) const;
  // The same for a child that is not (yet) a Field, e.g. an element of a bulk array.
  [[noreturn]] void FailAt(const std::string& child_path, const json& child,
                           const std::string& what) const;

  // Member `key` of this object (required: throws naming the missing field).
  Field operator[](const char* key) const;
  bool Has(const char* key) const;
  // Element i of this array (bounds checked).
  Field At(size_t i) const;
  // Requires an array; with `expected` >= 0 also its length.
  size_t ArraySize(long expected = -1) const;
  // Throws on members not in `known`, suggesting the near miss.
  void CheckKeys(std::initializer_list<const char*> known) const;

  double Number() const;  // finite number
  double NonNegative() const;
  double Positive() const;
  int Int() const;
  std::uint64_t UInt64() const;
  bool Bool() const;
  std::string String() const;
  Vec2 Point() const;                // [x, y]
  std::vector<Vec2> Points() const;  // [[x, y], ...]
  std::vector<int> Ints() const;
  Pose2 Pose() const;  // {"x", "y", "heading"}

 private:
  const json* value_;
  const std::string* source_;
  std::string path_;
};

// Element [i][j] of the 2-D number array `rows` (= parent) as a finite number, building the
// error path only on failure: the fast path for bulk per-frame arrays.
double NumberAt(const Field& rows, size_t i, size_t j);

}  // namespace scenario_io_internal
}  // namespace g2dp
