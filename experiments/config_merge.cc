// Config-tree merging (see config_merge.h).
#include "experiments/config_merge.h"

#include <string>

namespace g2dp {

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
