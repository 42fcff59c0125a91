// JSON field access with file / pointer / value error messages (see scenario_io_field.h).
#include "scenarios/scenario_io_field.h"

#include <cmath>
#include <limits>
#include <vector>

#include "core/near_miss.h"

namespace g2dp {
namespace scenario_io_internal {
namespace {

const char* TypeName(const json& value) { return value.type_name(); }

}  // namespace

std::string ShortDump(const json& value) {
  std::string text = value.dump(-1, ' ', false, json::error_handler_t::replace);
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

void Field::Fail(const std::string& what) const { FailAt(path_, *value_, what); }

void Field::FailAt(const std::string& child_path, const json& child,
                   const std::string& what) const {
  throw ScenarioFormatError(*source_ + ": field '" + (child_path.empty() ? "/" : child_path) +
                            "' " + what + " (value: " + ShortDump(child) + ")");
}

bool Field::Has(const char* key) const { return value_->is_object() && value_->contains(key); }

Field Field::operator[](const char* key) const {
  if (!value_->is_object()) Fail(std::string("must be an object, not ") + TypeName(*value_));
  const auto it = value_->find(key);
  if (it == value_->end()) {
    throw ScenarioFormatError(*source_ + ": field '" + path_ + "/" + key + "' is missing");
  }
  return Field(*it, *source_, path_ + "/" + key);
}

Field Field::At(size_t i) const {
  ArraySize();
  if (i >= value_->size()) Fail("has no element " + std::to_string(i));
  return Field((*value_)[i], *source_, path_ + "/" + std::to_string(i));
}

size_t Field::ArraySize(long expected) const {
  if (!value_->is_array()) Fail(std::string("must be an array, not ") + TypeName(*value_));
  const size_t size = value_->size();
  if (expected >= 0 && size != static_cast<size_t>(expected)) {
    throw ScenarioFormatError(*source_ + ": field '" + path_ + "' has " + std::to_string(size) +
                              " elements, expected " + std::to_string(expected));
  }
  return size;
}

void Field::CheckKeys(std::initializer_list<const char*> known) const {
  if (!value_->is_object()) Fail(std::string("must be an object, not ") + TypeName(*value_));
  const std::vector<std::string> names(known.begin(), known.end());
  for (const auto& item : value_->items()) {
    bool found = false;
    for (const std::string& name : names) found = found || item.key() == name;
    if (!found) {
      FailAt(
          path_ + "/" + item.key(), item.value(),
          "is not a known field" + DidYouMean(item.key(), names) + "; known: " + JoinNames(names));
    }
  }
}

double Field::Number() const {
  if (!value_->is_number()) Fail(std::string("must be a number, not ") + TypeName(*value_));
  const double x = value_->get<double>();
  if (!std::isfinite(x)) Fail("must be finite");
  return x;
}

double Field::NonNegative() const {
  const double x = Number();
  if (x < 0.0) Fail("must not be negative");
  return x;
}

double Field::Positive() const {
  const double x = Number();
  if (!(x > 0.0)) Fail("must be positive");
  return x;
}

int Field::Int() const {
  if (!value_->is_number_integer())
    Fail(std::string("must be an integer, not ") + TypeName(*value_));
  if (value_->is_number_unsigned()) {
    const auto u = value_->get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(std::numeric_limits<int>::max())) Fail("is out of range");
    return static_cast<int>(u);
  }
  const auto v = value_->get<std::int64_t>();
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
    Fail("is out of range");
  }
  return static_cast<int>(v);
}

std::uint64_t Field::UInt64() const {
  if (value_->is_number_unsigned()) return value_->get<std::uint64_t>();
  if (value_->is_number_integer()) Fail("must not be negative");
  Fail(std::string("must be an unsigned integer, not ") + TypeName(*value_));
}

bool Field::Bool() const {
  if (!value_->is_boolean()) Fail(std::string("must be true or false, not ") + TypeName(*value_));
  return value_->get<bool>();
}

std::string Field::String() const {
  if (!value_->is_string()) Fail(std::string("must be a string, not ") + TypeName(*value_));
  return value_->get<std::string>();
}

Vec2 Field::Point() const {
  ArraySize(2);
  return {NumberAt(*this, 0, -1), NumberAt(*this, 1, -1)};
}

std::vector<Vec2> Field::Points() const {
  const size_t n = ArraySize();
  std::vector<Vec2> points;
  points.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const json& row = (*value_)[i];
    if (!row.is_array() || row.size() != 2) {
      FailAt(path_ + "/" + std::to_string(i), row, "must be a point [x, y]");
    }
    points.emplace_back(NumberAt(*this, i, 0), NumberAt(*this, i, 1));
  }
  return points;
}

std::vector<int> Field::Ints() const {
  const size_t n = ArraySize();
  std::vector<int> values;
  values.reserve(n);
  for (size_t i = 0; i < n; ++i) values.push_back(At(i).Int());
  return values;
}

Pose2 Field::Pose() const {
  CheckKeys({"x", "y", "heading"});
  return Pose2{(*this)["x"].Number(), (*this)["y"].Number(), (*this)["heading"].Number()};
}

double NumberAt(const Field& rows, size_t i, size_t j) {
  const json& row = rows.value()[i];
  const json& cell = j == static_cast<size_t>(-1) ? row : row[j];
  if (cell.is_number()) {
    const double x = cell.get<double>();
    if (std::isfinite(x)) return x;
  }
  std::string path = rows.path() + "/" + std::to_string(i);
  if (j != static_cast<size_t>(-1)) path += "/" + std::to_string(j);
  rows.FailAt(path, cell, cell.is_number() ? "must be finite" : "must be a number");
}

}  // namespace scenario_io_internal
}  // namespace g2dp
