// What every output file records: the resolved config, the git revision, the build and the machine.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace g2dp {

struct Provenance {
  std::string git_revision;  // revision the binary was built from
  std::string build_type;
  std::string host;
  std::string cpu;
  int hardware_threads = 0;
  std::string timestamp;  // ISO 8601, UTC
  std::string command_line;
};

Provenance CurrentProvenance(const std::string& command_line = "");
// {"git_revision":..., ..., "config": <resolved config>}.
nlohmann::json ProvenanceJson(const Provenance& provenance,
                              const std::string& resolved_config_yaml);

}  // namespace g2dp
