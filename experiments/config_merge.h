// Merging config trees: a shipped config file with the user's overrides on top.
#pragma once

#include <yaml-cpp/yaml.h>

namespace g2dp {

// base <- overlay: maps merge key by key (recursively, overlay wins), anything else (scalars,
// sequences) is replaced by the overlay; a null or absent overlay keeps base. Returns a deep copy
// (neither input is modified).
YAML::Node MergeYaml(const YAML::Node& base, const YAML::Node& overlay);

}  // namespace g2dp
