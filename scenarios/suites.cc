// Built-in suites and parallel generation (see suites.h).
#include "scenarios/suites.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "core/near_miss.h"
#include "core/parallel.h"
#include "scenarios/scenario_types.h"

namespace g2dp {

const std::vector<std::string>& BuiltinSuiteNames() {
  static const std::vector<std::string> names = {"train", "val",      "hard",       "interplan",
                                                 "tune",  "train_dr", "hard_large", "train_close"};
  return names;
}

namespace {

// The hard suites' recipe: `per_type` scenes of every nuPlan type at difficulty 1, the
// lowest-scoring of three candidates each (suites.h), 3 % imperfect experts, 20 % imperfect agents.
void HardRecipe(std::uint64_t seed, int per_type, SuiteSpec* spec) {
  spec->seed = seed;
  for (const std::string& t : NuplanScenarioTypes()) spec->counts.push_back({t, per_type});
  spec->generator.difficulty = 1.0;
  spec->generator.imperfect_expert_share = 0.03;
  spec->generator.imperfect_agent_share = 0.2;
  spec->pool_factor = 3;
}

// The train suites' recipe: 250 scenes of every nuPlan type and 170 of every interPlan type,
// 5 % imperfect experts.
void TrainRecipe(std::uint64_t seed, SuiteSpec* spec) {
  spec->seed = seed;
  for (const std::string& t : NuplanScenarioTypes()) spec->counts.push_back({t, 250});
  for (const std::string& t : InterplanScenarioTypes()) spec->counts.push_back({t, 170});
  spec->generator.imperfect_expert_share = 0.05;
}

}  // namespace

SuiteSpec BuiltinSuite(const std::string& name) {
  SuiteSpec spec;
  spec.name = name;
  if (name == "train") {
    TrainRecipe(20260001, &spec);
  } else if (name == "train_dr") {
    // The train recipe with procedural domain randomisation towards the recorded suites' maps and
    // tracks (domain_randomization.h; the ranges are TAF-BW's and NGSIM's, docs/recorded_data.md).
    TrainRecipe(20260006, &spec);
    DomainRandomization& r = spec.generator.randomization;
    r.lane_width_min = 2.9;
    r.lane_width_max = 4.4;
    r.vehicle_keep_min = 0.15;
    r.vehicle_keep_max = 1.0;
    r.map_share = 0.8;
    r.map_spacing_min = 2.0;
    r.map_spacing_max = 20.0;
    r.position_noise_max = 0.08;
  } else if (name == "train_close") {
    // The train recipe with close, dense traffic: headways drawn over the recorded drivers'
    // range (US-101 p10 0.68 s, median 1.40 s; tafbw median 1.10 s) for traffic and expert, and
    // up to 2.5 times the traffic (US-101 has a median 10 vehicles within 30 m of the start,
    // train 3; docs/recorded_data.md, "The route's end"). Its own seed.
    TrainRecipe(20260008, &spec);
    DomainRandomization& r = spec.generator.randomization;
    r.headway_min = 0.6;
    r.headway_max = 2.0;
    r.density_scale_max = 2.5;
  } else if (name == "val") {
    spec.seed = 20260002;
    for (const std::string& t : NuplanScenarioTypes()) spec.counts.push_back({t, 20});
    spec.generator.imperfect_expert_share = 0.03;
  } else if (name == "hard") {
    HardRecipe(20260003, 12, &spec);
  } else if (name == "tune") {
    // The hard suite's recipe with its own seed: hyperparameters are chosen here, never on the
    // reporting suites (hard, interplan, val, the recorded ones).
    HardRecipe(20260005, 12, &spec);
  } else if (name == "hard_large") {
    // The hard recipe, three times the size, with its own seed: a reporting suite on which a
    // 3-point score difference is measurable (docs/benchmark.md).
    HardRecipe(20260007, 36, &spec);
  } else if (name == "interplan") {
    spec.seed = 20260004;
    for (const std::string& t : InterplanScenarioTypes()) spec.counts.push_back({t, 30});
    spec.generator.imperfect_expert_share = 0.03;
  } else {
    throw std::invalid_argument("unknown suite '" + name + "'" +
                                DidYouMean(name, BuiltinSuiteNames()) +
                                "; known: " + JoinNames(BuiltinSuiteNames()));
  }
  return spec;
}

namespace {
std::string EntryId(const std::string& suite, const std::string& type, int i) {
  char index[16];
  std::snprintf(index, sizeof(index), "%04d", i);
  return suite + "_" + type + "_" + index;
}
}  // namespace

std::vector<SuiteEntry> SuiteEntries(const SuiteSpec& spec, int count) {
  std::vector<SuiteEntry> out;
  for (const auto& [type, n] : spec.counts) {
    const int keep = count > 0 ? std::min(count, n) : n;
    for (int i = 0; i < keep; ++i) out.push_back({EntryId(spec.name, type, i), type});
  }
  return out;
}

namespace {

// Generates the entry's scenario and hands it to `use`; adds the draws to `attempts`. Returns ""
// or why it failed (no acceptable draw, or `use` threw, e.g. a scorer or a file write).
std::string TryGenerate(const SuiteSpec& spec, const SuiteEntry& entry, std::atomic<int>* attempts,
                        const std::function<void(const GeneratedScenario&)>& use) {
  int draws = spec.generator.max_attempts;
  try {
    const GeneratedScenario g = GenerateScenario(spec.generator, entry.type, entry.id, spec.seed);
    draws = g.attempts;
    use(g);
  } catch (const std::exception& e) {
    *attempts += draws;
    return std::string(e.what()).empty() ? "failed" : e.what();
  }
  *attempts += draws;
  return "";
}

// Generates and scores the candidates of a pool suite and returns the kept entries (the `count`
// lowest scores per type, in candidate order); fills result->candidates.
std::vector<SuiteEntry> SelectFromPool(const SuiteSpec& spec, const SuiteRunOptions& options,
                                       SuiteRunResult* result) {
  if (!options.scorer) {
    throw std::invalid_argument("suite '" + spec.name +
                                "' selects its scenarios by a scorer (SuiteRunOptions::scorer)");
  }
  const auto start = std::chrono::steady_clock::now();
  SuiteSpec pool = spec;
  for (auto& [type, n] : pool.counts) n *= spec.pool_factor;
  const int per_type = options.count > 0 ? options.count * spec.pool_factor : 0;
  const std::vector<SuiteEntry> candidates = SuiteEntries(pool, per_type);
  const double kFailed = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> scores(candidates.size(), kFailed);
  std::vector<std::string> problems(candidates.size());
  std::atomic<int> draws{0};
  ParallelFor(
      static_cast<int>(candidates.size()), options.threads,
      [&](int i) {
        problems[i] = TryGenerate(spec, candidates[i], &draws, [&](const GeneratedScenario& g) {
          scores[i] = options.scorer(g.scenario);
        });
        if (!problems[i].empty()) scores[i] = kFailed;
      },
      options.progress);
  std::vector<char> kept(candidates.size(), 0);
  for (const auto& [type, n] : spec.counts) {
    std::vector<int> idx;
    for (size_t i = 0; i < candidates.size(); ++i) {
      if (candidates[i].type == type && !std::isnan(scores[i])) idx.push_back(static_cast<int>(i));
    }
    std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return scores[a] < scores[b]; });
    const int keep = options.count > 0 ? std::min(options.count, n) : n;
    idx.resize(std::min<size_t>(idx.size(), keep));
    for (int i : idx) kept[i] = 1;
  }
  std::vector<SuiteEntry> entries;
  for (size_t i = 0; i < candidates.size(); ++i) {
    result->candidates.push_back(
        {candidates[i].id, candidates[i].type, scores[i], kept[i] != 0, problems[i]});
    if (kept[i]) entries.push_back(candidates[i]);
  }
  result->selection_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return entries;
}

}  // namespace

SuiteRunResult GenerateSuite(const SuiteSpec& spec, const SuiteRunOptions& options) {
  SuiteRunResult result;
  const std::vector<SuiteEntry> entries = spec.pool_factor > 1
                                              ? SelectFromPool(spec, options, &result)
                                              : SuiteEntries(spec, options.count);
  std::vector<std::string> failure(entries.size());
  std::atomic<int> attempts{0};
  ParallelFor(
      static_cast<int>(entries.size()), options.threads,
      [&](int i) {
        failure[i] = TryGenerate(spec, entries[i], &attempts, [&](const GeneratedScenario& g) {
          if (options.sink) options.sink(g);
        });
      },
      options.progress);
  for (size_t i = 0; i < entries.size(); ++i) {
    if (failure[i].empty()) {
      result.ids.push_back(entries[i].id);
    } else {
      result.failures.push_back(failure[i]);
    }
  }
  result.attempts = attempts.load();
  return result;
}

}  // namespace g2dp
