// Configuration: YAML parsed into per-component Options structs at one boundary.
//
// Every Options struct lists its fields once, with documentation, in a Visit method:
//
//   struct GuidanceOptions {
//     double scale = 0.5;
//     std::vector<int> window = {7, 8};
//     template <typename V> void Visit(V& v) {
//       v("scale", scale, "guidance scale lambda");
//       v("window", window, "solver steps (0-based) at which guidance is applied");
//     }
//     bool IsValid(std::string* error) const;  // optional
//   };
//
// ReadOptions fills it from a ConfigNode (unknown keys are errors naming the near miss; a wrong
// type names the path and value), WriteOptions turns it back into YAML for provenance, and
// ApplyOverride edits the tree with dotted `a.b=value` strings from the command line.
#pragma once

#include <yaml-cpp/yaml.h>

#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "core/near_miss.h"

namespace g2dp {

// A configuration error: message names the source, the dotted path and the value.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// base <- overlay: maps merged key by key (recursively), anything else replaced by the overlay;
// a null overlay keeps base. Returns a deep copy; neither input is modified.
YAML::Node MergeYaml(const YAML::Node& base, const YAML::Node& overlay);

// A YAML subtree with the dotted path that leads to it and the source it came from.
class ConfigNode {
 public:
  ConfigNode() : node_(YAML::NodeType::Map) {}
  ConfigNode(YAML::Node node, std::string source, std::string path = "")
      : node_(std::move(node)), source_(std::move(source)), path_(std::move(path)) {}

  // Throws ConfigError naming the file on unreadable or malformed YAML.
  static ConfigNode FromFile(const std::string& path);
  static ConfigNode FromString(const std::string& yaml, const std::string& source = "<string>");

  // Sets `a.b.c=value` (value parsed as YAML scalar / flow sequence), creating maps on the way.
  void ApplyOverride(const std::string& assignment);
  void ApplyOverrides(const std::vector<std::string>& assignments);

  bool Has(const std::string& key) const;
  // The child at `key` (an empty map when absent).
  ConfigNode Child(const std::string& key) const;
  // Keys of a map node, in file order.
  std::vector<std::string> Keys() const;
  bool IsMap() const { return !node_ || node_.IsMap() || node_.IsNull(); }

  const YAML::Node& yaml() const { return node_; }
  YAML::Node& yaml() { return node_; }
  const std::string& source() const { return source_; }
  const std::string& path() const { return path_; }
  std::string PathOf(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  // "file:line: field 'a.b' ..." prefix for error messages (the line of `key` in this map, else
  // of this node; "file: field ..." when the node came from no text).
  std::string Where(const std::string& key) const;
  // 1-based line of `key` in this map (of this node when key is empty or absent), -1 when unknown.
  int LineOf(const std::string& key) const;

 private:
  YAML::Node node_;
  std::string source_;
  std::string path_;
};

namespace config_internal {

template <typename T, typename = void>
struct HasVisit : std::false_type {};
template <typename T>
struct HasVisit<T, std::void_t<decltype(std::declval<T&>().Visit(std::declval<int&>()))>>
    : std::true_type {};

template <typename T, typename = void>
struct HasIsValid : std::false_type {};
template <typename T>
struct HasIsValid<
    T, std::void_t<decltype(std::declval<const T&>().IsValid(std::declval<std::string*>()))>>
    : std::true_type {};

template <typename T>
T ReadScalar(const ConfigNode& parent, const std::string& key) {
  try {
    return parent.yaml()[key].template as<T>();
  } catch (const YAML::Exception&) {
    throw ConfigError(parent.Where(key) + " has the wrong type or value '" +
                      YAML::Dump(parent.yaml()[key]) + "'");
  }
}

// Collects field names (for unknown-key checks) and reads values.
class Reader {
 public:
  explicit Reader(const ConfigNode& node) : node_(node) {}
  template <typename T>
  void operator()(const char* key, T& field, const char* /*doc*/ = "") {
    names_.insert(key);
    if (!node_.Has(key)) return;
    if constexpr (HasVisit<T>::value) {
      ReadInto(node_.Child(key), &field);
    } else {
      field = ReadScalar<T>(node_, key);
    }
  }
  const std::set<std::string>& names() const { return names_; }

  template <typename T>
  static void ReadInto(const ConfigNode& node, T* options);

 private:
  const ConfigNode& node_;
  std::set<std::string> names_;
};

class Writer {
 public:
  template <typename T>
  void operator()(const char* key, const T& field, const char* /*doc*/ = "") {
    if constexpr (HasVisit<T>::value) {
      Writer child;
      const_cast<T&>(field).Visit(child);
      node_[key] = child.node();
    } else {
      node_[key] = field;
    }
  }
  const YAML::Node& node() const { return node_; }

 private:
  YAML::Node node_{YAML::NodeType::Map};
};

// Lists "key: doc (default)" lines for --help style output.
class Describer {
 public:
  explicit Describer(std::string prefix) : prefix_(std::move(prefix)) {}
  template <typename T>
  void operator()(const char* key, const T& field, const char* doc = "") {
    const std::string path = prefix_.empty() ? key : prefix_ + "." + key;
    if constexpr (HasVisit<T>::value) {
      Describer child(path);
      const_cast<T&>(field).Visit(child);
      lines_.insert(lines_.end(), child.lines_.begin(), child.lines_.end());
    } else {
      YAML::Emitter out;
      out << YAML::Flow << YAML::Node(field);
      lines_.push_back(path + " = " + out.c_str() + "    " + doc);
    }
  }
  std::vector<std::string> lines_;

 private:
  std::string prefix_;
};

template <typename T>
void Reader::ReadInto(const ConfigNode& node, T* options) {
  if (!node.IsMap()) throw ConfigError(node.Where("") + " must be a map of options");
  Reader reader(node);
  options->Visit(reader);
  const std::vector<std::string> known(reader.names().begin(), reader.names().end());
  for (const std::string& key : node.Keys()) {
    if (!reader.names().count(key)) {
      throw ConfigError(node.Where(key) + " is not a known option" + DidYouMean(key, known) +
                        "; known: " + JoinNames(known));
    }
  }
  if constexpr (HasIsValid<T>::value) {
    std::string error;
    if (!options->IsValid(&error)) throw ConfigError(node.Where("") + " is invalid: " + error);
  }
}

}  // namespace config_internal

// Fills `options` from `node` over its in-class defaults. Throws ConfigError on unknown keys
// (with a near-miss suggestion), wrong types, and options whose IsValid fails.
template <typename T>
void ReadOptions(const ConfigNode& node, T* options) {
  config_internal::Reader::ReadInto(node, options);
}

template <typename T>
T ReadOptions(const ConfigNode& node) {
  T options;
  ReadOptions(node, &options);
  return options;
}

// The options as a YAML map (every field, resolved), for provenance records.
template <typename T>
YAML::Node WriteOptions(const T& options) {
  config_internal::Writer writer;
  const_cast<T&>(options).Visit(writer);
  return writer.node();
}

// "path = default    doc" lines describing every field.
template <typename T>
std::vector<std::string> DescribeOptions(const T& options, const std::string& prefix = "") {
  config_internal::Describer describer(prefix);
  const_cast<T&>(options).Visit(describer);
  return describer.lines_;
}

}  // namespace g2dp
