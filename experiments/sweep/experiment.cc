// Experiment files and their job lists (see experiment.h).
#include "experiments/sweep/experiment.h"

#include <algorithm>
#include <set>
#include <stdexcept>

namespace g2dp {
namespace {

void RequireKnownKeys(const ConfigNode& node, const std::vector<std::string>& known) {
  for (const std::string& key : node.Keys()) {
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      throw ConfigError(node.Where(key) + " is not a known key" + DidYouMean(key, known) +
                        "; known: " + JoinNames(known));
    }
  }
}

template <typename T>
std::vector<T> ReadList(const ConfigNode& node, const std::string& key) {
  const YAML::Node list = node.yaml()[key];
  if (!list.IsSequence() || list.size() == 0) {
    throw ConfigError(node.Where(key) + " must be a non-empty list");
  }
  std::vector<T> values;
  for (const YAML::Node& item : list) {
    try {
      values.push_back(item.as<T>());
    } catch (const YAML::Exception&) {
      throw ConfigError(node.Where(key) + ": entry '" + YAML::Dump(item) + "' has the wrong type");
    }
  }
  return values;
}

// A map of dotted keys to scalars or lists -> "key=value" overrides.
std::vector<std::string> ReadOverrides(const ConfigNode& node, const std::string& key) {
  std::vector<std::string> overrides;
  if (!node.Has(key)) return overrides;
  const YAML::Node map = node.yaml()[key];
  if (!map.IsMap()) throw ConfigError(node.Where(key) + " must be a map of dotted keys to values");
  for (const auto& entry : map) {
    YAML::Emitter value;
    value << YAML::Flow << entry.second;
    overrides.push_back(entry.first.as<std::string>() + "=" + value.c_str());
  }
  return overrides;
}

ExperimentVariant ParseVariant(const ConfigNode& node) {
  RequireKnownKeys(node,
                   {"label", "planner", "overrides", "refiner", "refiner_overrides", "simulator"});
  ExperimentVariant variant;
  if (!node.Has("planner")) throw ConfigError(node.Where("planner") + " is missing");
  variant.planner = config_internal::ReadScalar<std::string>(node, "planner");
  if (node.Has("refiner"))
    variant.refiner = config_internal::ReadScalar<std::string>(node, "refiner");
  variant.label =
      node.Has("label")
          ? config_internal::ReadScalar<std::string>(node, "label")
          : variant.planner + (variant.refiner == "none" ? "" : " + " + variant.refiner);
  variant.overrides = ReadOverrides(node, "overrides");
  variant.refiner_overrides = ReadOverrides(node, "refiner_overrides");
  variant.simulator_overrides = ReadOverrides(node, "simulator");
  return variant;
}

// Throws a ConfigError at `where` unless `label` names a variant.
void RequireLabel(const std::string& where, const std::string& label,
                  const std::set<std::string>& labels) {
  if (labels.count(label)) return;
  throw ConfigError(where + ": no variant labelled '" + label + "'" +
                    DidYouMean(label, std::vector<std::string>(labels.begin(), labels.end())));
}

// `key`: a list of N-label lists of variants, each shaped as `shape` says (absent: none).
template <size_t N>
std::vector<std::array<std::string, N>> ReadLabelLists(const ConfigNode& node,
                                                       const std::string& key,
                                                       const std::string& shape,
                                                       const std::set<std::string>& labels) {
  std::vector<std::array<std::string, N>> out;
  if (!node.Has(key)) return out;
  const YAML::Node list = node.yaml()[key];
  if (!list.IsSequence()) throw ConfigError(node.Where(key) + " must be a list of comparisons");
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string where = node.Where(key + "." + std::to_string(i));
    if (!list[i].IsSequence() || list[i].size() != N) {
      throw ConfigError(where + " must be " + shape + " variant labels");
    }
    std::array<std::string, N> c;
    for (size_t k = 0; k < N; ++k) {
      c[k] = list[i][k].as<std::string>();
      RequireLabel(where, c[k], labels);
    }
    out.push_back(c);
  }
  return out;
}

}  // namespace

const ExperimentVariant& Experiment::Variant(const std::string& label) const {
  for (const ExperimentVariant& v : variants) {
    if (v.label == label) return v;
  }
  throw std::invalid_argument(source + ": no variant labelled '" + label + "'");
}

std::vector<std::string> Experiment::Labels() const {
  std::vector<std::string> labels;
  for (const ExperimentVariant& v : variants) labels.push_back(v.label);
  return labels;
}

ReportOptions ReportOptionsOf(const Experiment& e) {
  ReportOptions options;
  options.suites = e.suites;
  options.modes = e.modes;
  options.overview = e.overview;
  options.failure_counts = e.failure_counts;
  options.by_type = e.by_type;
  options.latency = e.latency;
  options.dependency = e.dependency;
  options.comparisons = e.comparisons;
  return options;
}

Experiment ParseExperiment(const ConfigNode& node) {
  RequireKnownKeys(node, {"name", "description", "suites", "modes", "seeds", "baseline", "limit",
                          "stride", "simulator", "diagnostics", "overview", "failure_counts",
                          "by_type", "latency", "dependency", "comparisons", "variants"});
  Experiment e;
  e.source = node.source();
  if (!node.Has("name")) throw ConfigError(node.Where("name") + " is missing");
  e.name = config_internal::ReadScalar<std::string>(node, "name");
  if (node.Has("description")) {
    e.description = config_internal::ReadScalar<std::string>(node, "description");
  }
  e.suites = ReadList<std::string>(node, "suites");
  if (node.Has("modes")) e.modes = ReadList<std::string>(node, "modes");
  for (const std::string& mode : e.modes) {
    if (mode != "nr" && mode != "r") {
      throw ConfigError(node.Where("modes") + ": mode '" + mode + "' is not nr or r");
    }
  }
  if (node.Has("seeds")) e.seeds = ReadList<int>(node, "seeds");
  if (node.Has("limit")) e.limit = config_internal::ReadScalar<int>(node, "limit");
  if (e.limit < 0) throw ConfigError(node.Where("limit") + " must be >= 0");
  if (node.Has("stride")) e.stride = config_internal::ReadScalar<int>(node, "stride");
  if (e.stride < 1) throw ConfigError(node.Where("stride") + " must be >= 1");
  e.simulator_overrides = ReadOverrides(node, "simulator");
  if (node.Has("diagnostics")) {
    const std::string level = config_internal::ReadScalar<std::string>(node, "diagnostics");
    if (level == "true") {
      e.diagnostics = Experiment::Diagnostics::kAll;
    } else if (level == "closed_loop") {
      e.diagnostics = Experiment::Diagnostics::kClosedLoop;
    } else if (level != "false") {
      throw ConfigError(node.Where("diagnostics") + " must be true, false or closed_loop, got '" +
                        level + "'");
    }
  }
  if (node.Has("overview")) e.overview = config_internal::ReadScalar<bool>(node, "overview");
  if (node.Has("failure_counts")) {
    e.failure_counts = config_internal::ReadScalar<bool>(node, "failure_counts");
  }
  if (node.Has("by_type")) e.by_type = config_internal::ReadScalar<bool>(node, "by_type");
  if (node.Has("latency")) e.latency = config_internal::ReadScalar<bool>(node, "latency");
  const YAML::Node variants = node.yaml()["variants"];
  if (!variants.IsSequence() || variants.size() == 0) {
    throw ConfigError(node.Where("variants") + " must be a non-empty list");
  }
  std::set<std::string> labels;
  for (size_t i = 0; i < variants.size(); ++i) {
    const ConfigNode entry(variants[i], node.source(),
                           node.PathOf("variants." + std::to_string(i)));
    if (!variants[i].IsMap()) throw ConfigError(entry.Where("") + " must be a map");
    ExperimentVariant variant = ParseVariant(entry);
    if (!labels.insert(variant.label).second) {
      throw ConfigError(entry.Where("label") + ": '" + variant.label + "' is used twice");
    }
    e.variants.push_back(std::move(variant));
  }
  e.baseline = node.Has("baseline") ? config_internal::ReadScalar<std::string>(node, "baseline")
                                    : e.variants.front().label;
  RequireLabel(node.Where("baseline"), e.baseline, labels);
  e.dependency =
      ReadLabelLists<4>(node, "dependency", "[without_1, with_1, without_2, with_2]", labels);
  e.comparisons = ReadLabelLists<2>(node, "comparisons", "[A, B]", labels);
  return e;
}

Experiment ReadExperiment(const std::string& path) {
  return ParseExperiment(ConfigNode::FromFile(path));
}

Shard Shard::Parse(const std::string& text) {
  Shard shard;
  const size_t slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument(text);
    size_t used = 0;
    shard.index = std::stoi(text.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument(text);
    shard.count = std::stoi(text.substr(slash + 1), &used);
    if (used != text.size() - slash - 1) throw std::invalid_argument(text);
  } catch (const std::logic_error&) {
    throw std::invalid_argument("shard '" + text + "' is not K/N");
  }
  if (shard.count < 1 || shard.index < 1 || shard.index > shard.count) {
    throw std::invalid_argument("shard '" + text + "' needs 1 <= K <= N");
  }
  return shard;
}

std::string Shard::ToString() const { return std::to_string(index) + "/" + std::to_string(count); }

std::vector<ExperimentJob> ExperimentJobs(const Experiment& experiment,
                                          const SuiteLister& suite_files) {
  std::vector<ExperimentJob> jobs;
  for (const std::string& suite : experiment.suites) {
    std::vector<std::string> files;
    const std::vector<std::string> listed = suite_files(suite);
    for (size_t i = 0; i < listed.size(); i += experiment.stride) files.push_back(listed[i]);
    if (experiment.limit > 0 && static_cast<int>(files.size()) > experiment.limit) {
      files.resize(experiment.limit);
    }
    for (const ExperimentVariant& variant : experiment.variants) {
      for (int seed : experiment.seeds) {
        for (const std::string& mode : experiment.modes) {
          for (const std::string& file : files) {
            jobs.push_back(ExperimentJob{variant.label, suite, mode, seed, file});
          }
        }
      }
    }
  }
  return jobs;
}

std::vector<std::string> JobPlannerOverrides(const ExperimentVariant& variant, int seed) {
  std::vector<std::string> overrides = variant.overrides;
  if (seed != 0) overrides.push_back("diffusion.seed=" + std::to_string(seed));
  return overrides;
}

}  // namespace g2dp
