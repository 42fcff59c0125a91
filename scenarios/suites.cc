// Built-in suites and parallel generation (see suites.h).
#include "scenarios/suites.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include "core/near_miss.h"
#include "scenarios/scenario_checks.h"
#include "scenarios/scenario_types.h"

namespace g2dp {

const std::vector<std::string>& BuiltinSuiteNames() {
  static const std::vector<std::string> names = {"train", "val", "hard", "interplan"};
  return names;
}

SuiteSpec BuiltinSuite(const std::string& name) {
  SuiteSpec spec;
  spec.name = name;
  if (name == "train") {
    spec.seed = 20260001;
    for (const std::string& t : NuplanScenarioTypes()) spec.counts.push_back({t, 250});
    for (const std::string& t : InterplanScenarioTypes()) spec.counts.push_back({t, 170});
    spec.generator.imperfect_expert_share = 0.05;
  } else if (name == "val") {
    spec.seed = 20260002;
    for (const std::string& t : NuplanScenarioTypes()) spec.counts.push_back({t, 20});
    spec.generator.imperfect_expert_share = 0.03;
  } else if (name == "hard") {
    spec.seed = 20260003;
    for (const std::string& t : NuplanScenarioTypes()) spec.counts.push_back({t, 12});
    spec.generator.difficulty = 1.0;
    spec.generator.imperfect_expert_share = 0.03;
    spec.generator.imperfect_agent_share = 0.2;
    spec.pool_factor = 3;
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

double HeuristicDifficulty(const Scenario& sc) {
  if (!sc.has_expert_log()) return 1.0;
  const EgoPathFrame path(sc);
  double headway = 1e9;
  for (int k = sc.start_frame(); k < sc.num_frames; ++k) {
    const double v = std::max(sc.expert_log[k].vx, 1.0);
    for (const Agent& a : sc.agents) {
      const double gap = path.GapAhead(a, k, 2.0);
      if (gap > -1e8) headway = std::min(headway, std::max(0.0, gap) / v);
    }
  }
  const Vec2 c = EgoBoxAt(sc, sc.start_frame()).center;
  int near = 0;
  for (const Agent& a : sc.agents) {
    if (a.ValidAt(sc.start_frame()) && (a.states[sc.start_frame()].position() - c).norm() < 30.0)
      ++near;
  }
  return std::min(1.0, headway / 3.0) * std::max(0.2, 1.0 - near / 40.0);
}

namespace {

// Runs `job(i)` for i in [0, n) on `threads` workers, reporting progress from this thread.
void ParallelFor(int n, int threads, const std::function<void(int)>& job,
                 const std::function<void(int, int)>& progress) {
  std::atomic<int> next{0}, done{0};
  auto worker = [&] {
    for (int i = next++; i < n; i = next++) {
      job(i);
      ++done;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, threads); ++t) pool.emplace_back(worker);
  auto last = std::chrono::steady_clock::now();
  while (progress && done.load() < n) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    if (std::chrono::steady_clock::now() - last > std::chrono::seconds(1)) {
      last = std::chrono::steady_clock::now();
      progress(done.load(), n);
    }
  }
  for (std::thread& t : pool) t.join();
  if (progress) progress(n, n);
}

}  // namespace

SuiteRunResult GenerateSuite(const SuiteSpec& spec, const SuiteRunOptions& options) {
  SuiteRunResult result;
  std::vector<SuiteEntry> entries = SuiteEntries(spec, options.count);
  if (spec.pool_factor > 1) {
    // Score pool_factor x the kept count per type and keep the hardest (lowest score).
    SuiteSpec pool = spec;
    for (auto& [type, n] : pool.counts) n *= spec.pool_factor;
    const int per_type = options.count > 0 ? options.count * spec.pool_factor : 0;
    const std::vector<SuiteEntry> candidates = SuiteEntries(pool, per_type);
    std::vector<double> scores(candidates.size(), 2.0);
    const ScenarioScorer scorer =
        options.scorer ? options.scorer : ScenarioScorer(HeuristicDifficulty);
    ParallelFor(
        static_cast<int>(candidates.size()), options.threads,
        [&](int i) {
          try {
            const GeneratedScenario g =
                GenerateScenario(spec.generator, candidates[i].type, candidates[i].id, spec.seed);
            scores[i] = scorer(g.scenario);
          } catch (const GenerationError&) {
          }
        },
        options.progress);
    entries.clear();
    for (const auto& [type, n] : spec.counts) {
      std::vector<int> idx;
      for (size_t i = 0; i < candidates.size(); ++i) {
        if (candidates[i].type == type && scores[i] <= 1.0) idx.push_back(static_cast<int>(i));
      }
      std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return scores[a] < scores[b]; });
      const int keep = options.count > 0 ? std::min(options.count, n) : n;
      idx.resize(std::min<size_t>(idx.size(), keep));
      std::sort(idx.begin(), idx.end());
      for (int i : idx) entries.push_back(candidates[i]);
    }
  }
  std::vector<int> accepted(entries.size(), 0);
  std::vector<std::string> failure(entries.size());
  std::atomic<int> attempts{0};
  ParallelFor(
      static_cast<int>(entries.size()), options.threads,
      [&](int i) {
        try {
          const GeneratedScenario g =
              GenerateScenario(spec.generator, entries[i].type, entries[i].id, spec.seed);
          attempts += g.attempts;
          accepted[i] = 1;
          if (options.sink) options.sink(g);
        } catch (const GenerationError& e) {
          attempts += spec.generator.max_attempts;
          failure[i] = e.what();
        }
      },
      options.progress);
  for (size_t i = 0; i < entries.size(); ++i) {
    if (accepted[i]) {
      result.ids.push_back(entries[i].id);
    } else {
      result.failures.push_back(failure[i]);
    }
  }
  result.attempts = attempts.load();
  return result;
}

}  // namespace g2dp
