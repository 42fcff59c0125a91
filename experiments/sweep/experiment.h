// An experiment: variants (a named planner with overrides, an optional refiner with overrides) x
// suites x modes x seeds, read from one YAML file (experiments/ablations/*.yaml):
//
//   name: guidance_modality
//   description: Table III of the paper, None / Sparse (Oracle) / Grid
//   suites: [hard]              # names under data/suites, or folders
//   modes: [nr]
//   seeds: [0]                  # diffusion.seed of the diffusion planners (0: the file's own)
//   baseline: None              # the variant the deltas are taken against (default: the first)
//   limit: 0                    # only the first N scenarios of each suite (0: all)
//   stride: 1                   # every k-th scenario (5: a stratified fifth of a suite)
//   simulator: {}               # SimulatorOptions overrides
//   diagnostics: false          # closed_loop: the plan-to-plan change, the plans' largest
//                               # acceleration (evaluation/plan_consistency.h) and the at-fault
//                               # collisions by type of every variant, and with a refiner how often
//                               # it kept the sample (refine_*); true: that and the open-loop
//                               # diagnostics of every guided-planner variant (experiments/
//                               # assembly/open_loop_diagnostics.h: a second, unguided sampling
//                               # and an occupancy prediction per call); to diagnostics.csv
//   overview: false             # the report begins with the score (and delta) of each variant
//                               # per suite and mode in one table, the paper's layout
//   failure_counts: false       # the report adds the scenes below 1 on each metric per variant
//   by_type: false              # the report adds the score of each variant by scenario type
//   latency: false              # the report adds each variant's planner ms per call
//   dependency: []              # [without_1, with_1, without_2, with_2] variant labels each: the
//                               # report adds both paired deltas and their difference, by scenario
//   comparisons: []             # [A, B] variant labels each: the report ends with one table of
//                               # the paired score delta A - B per suite and mode
//   variants:
//     - {label: None, planner: unguided}
//     - {label: Sparse (Oracle), planner: sparse_oracle}
//     - {label: Grid, planner: grid, overrides: {guidance.scale: 5.0}}
//     - {label: Grid + pdm, planner: grid, refiner: pdm, refiner_overrides: {pdm.horizon_steps:
//     30}}
//
// Overrides are dotted keys of the planner's (resp. refiner's) config, as on the `g2dp simulate`
// command line. Every (variant, suite, mode, seed, scenario) is one job; the job list is in a fixed
// order, so a shard K/N (jobs whose index is K-1 mod N) is the same on every machine.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "core/config.h"
#include "experiments/report/experiment_report.h"

namespace g2dp {

struct ExperimentVariant {
  std::string label;
  std::string planner;
  std::vector<std::string> overrides;  // "key.path=value" for the planner's config
  std::string refiner = "none";
  std::vector<std::string> refiner_overrides;  // for the refiner's config
  // "key.path=value" for the simulator, applied after the experiment's `simulator:` section
  std::vector<std::string> simulator_overrides;
};

struct Experiment {
  std::string name;
  std::string description;
  std::string source;  // the file it was read from
  std::vector<ExperimentVariant> variants;
  std::vector<std::string> suites;
  std::vector<std::string> modes = {"nr"};
  std::vector<int> seeds = {0};
  std::string baseline;  // a variant label
  int limit = 0;
  int stride = 1;
  std::vector<std::string> simulator_overrides;
  // What diagnostics.csv records: nothing, the closed-loop diagnostics (plan change, plan
  // acceleration, at-fault collisions by type), or those and the open-loop diagnostics of the
  // guided-planner variants.
  enum class Diagnostics { kNone, kClosedLoop, kAll };
  Diagnostics diagnostics = Diagnostics::kNone;
  bool records_diagnostics() const { return diagnostics != Diagnostics::kNone; }
  bool overview = false;        // the report's tables over every (suite, mode)
  bool failure_counts = false;  // the report's failure-count tables (experiment_report.h)
  bool by_type = false;         // the report's score-by-type tables
  bool latency = false;         // the report's planner-time tables
  std::vector<std::array<std::string, 4>> dependency;   // the report's dependency tables
  std::vector<std::array<std::string, 2>> comparisons;  // the report's last table: A - B pairs

  const ExperimentVariant& Variant(const std::string& label) const;  // throws naming the label
  std::vector<std::string> Labels() const;                           // the variants', in order
};

// The report options the experiment's file asks for (failure counts, by type, latency); the rest
// default.
ReportOptions ReportOptionsOf(const Experiment& e);

// Throws ConfigError naming the file and field on unknown keys, missing or duplicate labels,
// unknown modes, an unknown baseline or an empty list.
Experiment ReadExperiment(const std::string& path);
Experiment ParseExperiment(const ConfigNode& node);

// One closed-loop run to do.
struct ExperimentJob {
  std::string variant;
  std::string suite;  // the name as given in the file
  std::string mode;   // nr | r
  int seed = 0;
  std::string scenario;  // the scenario file
};

// "K/N" with 1 <= K <= N; throws std::invalid_argument naming the text otherwise.
struct Shard {
  int index = 1, count = 1;
  static Shard Parse(const std::string& text);
  bool Holds(size_t job) const { return static_cast<int>(job % count) == index - 1; }
  std::string ToString() const;
};

// Lists a suite's scenario files (for `g2dp`: ListSuiteFiles(ResolveSuitePath(suite))).
using SuiteLister = std::function<std::vector<std::string>(const std::string& suite)>;

// Every job of the experiment in its fixed order: suites, then variants, seeds, modes, scenario
// files (as listed; every `stride`-th, then the first `limit`).
std::vector<ExperimentJob> ExperimentJobs(const Experiment& experiment,
                                          const SuiteLister& suite_files);

// The planner overrides of a job: the variant's, then `diffusion.seed=<seed>` when seed != 0
// (seeds apply to planners with a diffusion sampler; seed 0 is each file's own default).
std::vector<std::string> JobPlannerOverrides(const ExperimentVariant& variant, int seed);

}  // namespace g2dp
