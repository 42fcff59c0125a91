// YAML configuration nodes and dotted overrides (see config.h).
#include "core/config.h"

#include <algorithm>
#include <fstream>
#include <sstream>

namespace g2dp {
namespace {

std::vector<std::string> SplitDots(const std::string& path) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(path);
  while (std::getline(in, part, '.')) parts.push_back(part);
  return parts;
}

}  // namespace

ConfigNode ConfigNode::FromFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open config file");
  std::stringstream text;
  text << in.rdbuf();
  return FromString(text.str(), path);
}

ConfigNode ConfigNode::FromString(const std::string& yaml, const std::string& source) {
  YAML::Node node;
  try {
    node = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ": malformed YAML: " + e.what());
  }
  if (!node || node.IsNull()) node = YAML::Node(YAML::NodeType::Map);
  return ConfigNode(node, source);
}

void ConfigNode::ApplyOverride(const std::string& assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos) {
    throw ConfigError("override '" + assignment + "' must have the form key.path=value");
  }
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  const std::vector<std::string> parts = SplitDots(key);
  if (key.empty() || parts.empty() || key.back() == '.' ||
      std::find(parts.begin(), parts.end(), "") != parts.end()) {
    throw ConfigError("override '" + assignment + "' has an empty key path");
  }
  YAML::Node value;
  try {
    value = text.empty() ? YAML::Node(std::string()) : YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError("override '" + assignment + "': malformed value: " + e.what());
  }
  if (!node_ || node_.IsNull()) node_ = YAML::Node(YAML::NodeType::Map);
  if (!node_.IsMap())
    throw ConfigError("override '" + assignment + "': " + Where("") + " is not a map");
  YAML::Node cursor = node_;
  std::string walked = path_;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    walked = walked.empty() ? parts[i] : walked + "." + parts[i];
    YAML::Node next = cursor[parts[i]];
    if (!next || next.IsNull()) {
      next = YAML::Node(YAML::NodeType::Map);
      cursor[parts[i]] = next;
      next.reset(cursor[parts[i]]);
    } else if (!next.IsMap()) {
      throw ConfigError("override '" + assignment + "': field '" + walked +
                        "' is not a map and cannot hold '" + parts[i + 1] + "'");
    }
    cursor.reset(next);
  }
  cursor[parts.back()] = value;
}

void ConfigNode::ApplyOverrides(const std::vector<std::string>& assignments) {
  for (const std::string& assignment : assignments) ApplyOverride(assignment);
}

bool ConfigNode::Has(const std::string& key) const {
  if (!node_ || !node_.IsMap()) return false;
  const YAML::Node& node = node_;
  return static_cast<bool>(node[key]);
}

ConfigNode ConfigNode::Child(const std::string& key) const {
  if (!Has(key)) return ConfigNode(YAML::Node(YAML::NodeType::Map), source_, PathOf(key));
  const YAML::Node& node = node_;
  return ConfigNode(node[key], source_, PathOf(key));
}

std::vector<std::string> ConfigNode::Keys() const {
  std::vector<std::string> keys;
  if (!node_ || !node_.IsMap()) return keys;
  for (const auto& entry : node_) keys.push_back(entry.first.as<std::string>());
  return keys;
}

int ConfigNode::LineOf(const std::string& key) const {
  if (!node_) return -1;
  YAML::Mark mark = node_.Mark();
  if (!key.empty() && node_.IsMap()) {
    for (const auto& entry : node_) {
      if (entry.first.IsScalar() && entry.first.Scalar() == key) mark = entry.first.Mark();
    }
  }
  return mark.is_null() ? -1 : mark.line + 1;
}

std::string ConfigNode::Where(const std::string& key) const {
  const std::string field = key.empty() ? path_ : PathOf(key);
  std::string source = source_.empty() ? "<config>" : source_;
  const int line = LineOf(key);
  if (line > 0) source += ":" + std::to_string(line);
  if (field.empty()) return source + ": top level";
  return source + ": field '" + field + "'";
}

YAML::Node MergeYaml(const YAML::Node& base, const YAML::Node& overlay) {
  if (!overlay || overlay.IsNull()) return YAML::Clone(base);
  if (!base || !base.IsMap() || !overlay.IsMap()) return YAML::Clone(overlay);
  YAML::Node merged = YAML::Clone(base);
  for (const auto& entry : overlay) {
    const std::string key = entry.first.as<std::string>();
    merged[key] = MergeYaml(base[key], entry.second);
  }
  return merged;
}

}  // namespace g2dp
