// Build and machine provenance for result files (see provenance.h).
#include "core/provenance.h"

#include <unistd.h>

#include <ctime>
#include <fstream>
#include <thread>

#include "g2dp_git_revision.h"  // generated at build time (cmake/GitRevision.cmake)
#ifndef G2DP_BUILD_TYPE
#define G2DP_BUILD_TYPE "unknown"
#endif

namespace g2dp {
namespace {

std::string HostName() {
  char buffer[256] = {};
  if (gethostname(buffer, sizeof(buffer) - 1) != 0) return "unknown";
  return buffer;
}

// The first "model name" entry of /proc/cpuinfo.
std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) != 0) continue;
    const size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    const size_t start = line.find_first_not_of(" \t", colon + 1);
    return start == std::string::npos ? "unknown" : line.substr(start);
  }
  return "unknown";
}

std::string UtcTimestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof(buffer), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buffer;
}

}  // namespace

Provenance CurrentProvenance(const std::string& command_line) {
  Provenance p;
  p.git_revision = G2DP_GIT_REVISION;
  p.build_type = G2DP_BUILD_TYPE;
  if (p.git_revision.empty()) p.git_revision = "unknown";
  if (p.build_type.empty()) p.build_type = "unknown";
  p.host = HostName();
  p.cpu = CpuModel();
  p.hardware_threads = static_cast<int>(std::thread::hardware_concurrency());
  p.timestamp = UtcTimestamp();
  p.command_line = command_line;
  return p;
}

nlohmann::json ProvenanceJson(const Provenance& provenance,
                              const std::string& resolved_config_yaml) {
  return nlohmann::json{{"git_revision", provenance.git_revision},
                        {"build_type", provenance.build_type},
                        {"host", provenance.host},
                        {"cpu", provenance.cpu},
                        {"hardware_threads", provenance.hardware_threads},
                        {"timestamp", provenance.timestamp},
                        {"command_line", provenance.command_line},
                        {"config", resolved_config_yaml}};
}

}  // namespace g2dp
