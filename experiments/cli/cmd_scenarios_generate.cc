// `g2dp scenarios generate | list | stats`: the procedural suites (scenarios/suites.h).
//
//   g2dp scenarios generate --suite val [--out data/suites/val] [--threads 2] [--count 5]
//   g2dp scenarios list data/suites/val
//   g2dp scenarios stats data/suites/val [--threads 2] [--no-metrics]
//
// The hard suite is selected here, not in scenarios/ (which knows no planner): every candidate is
// scored by the IDM planner's nuPlan score in non-reactive closed loop (evaluation/), and the
// lowest-scoring third per type is kept (scenarios/suites.h); the scores go to selection.csv.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <thread>

#include "core/parallel.h"
#include "evaluation/baseline_planners.h"
#include "evaluation/simulator.h"
#include "experiments/cli/commands.h"
#include "scenarios/scenario_io.h"
#include "scenarios/suites.h"

namespace g2dp {
namespace {

// nuPlan score of the IDM planner in non-reactive closed loop: the hard suite's selection score.
double IdmPlannerScore(const Scenario& scenario) {
  IdmPlanner planner;
  const Simulator simulator;
  return simulator.RunAndEvaluate(scenario, planner, SimulationMode::kNonReactive).scores.score;
}

void PrintProgress(int done, int total, std::chrono::steady_clock::time_point start) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double eta = done > 0 ? elapsed * (total - done) / done : 0.0;
  std::fprintf(stderr, "\r  %d / %d scenarios, %.0f s elapsed, ETA %.0f s   ", done, total, elapsed,
               eta);
  if (done == total) std::fprintf(stderr, "\n");
}

// Writes `<out>/selection.csv` (id, type, idm_score, kept; score empty for failed candidates) and
// prints the selection: share kept, score distribution of the pool and of the kept, per type.
void ReportSelection(const std::string& out, const SuiteRunResult& result) {
  std::string csv = "id,type,idm_score,kept\n";
  struct TypeSelection {
    int candidates = 0, scored = 0, kept = 0, kept_below_one = 0;
    double pool_sum = 0.0, kept_sum = 0.0, kept_max = 0.0;
  };
  std::map<std::string, TypeSelection> by_type;
  TypeSelection all;
  for (const CandidateScore& c : result.candidates) {
    const bool scored = !std::isnan(c.score);
    csv += c.id + "," + c.type + "," + (scored ? std::to_string(c.score) : "") + "," +
           (c.kept ? "1" : "0") + "\n";
    for (TypeSelection* t : {&by_type[c.type], &all}) {
      ++t->candidates;
      if (!scored) continue;
      ++t->scored;
      t->pool_sum += c.score;
      if (!c.kept) continue;
      ++t->kept;
      t->kept_sum += c.score;
      t->kept_max = std::max(t->kept_max, c.score);
      t->kept_below_one += c.score < 1.0 ? 1 : 0;
    }
  }
  WriteFileAtomic(out + "/selection.csv", csv);
  std::printf("%-56s %6s %6s %5s %10s %10s %9s\n", "type (IDM planner score, NR)", "cands",
              "scored", "kept", "pool mean", "kept mean", "kept max");
  auto row = [](const std::string& name, const TypeSelection& t) {
    std::printf("%-56s %6d %6d %5d %10.3f %10.3f %9.3f\n", name.c_str(), t.candidates, t.scored,
                t.kept, t.pool_sum / std::max(1, t.scored), t.kept_sum / std::max(1, t.kept),
                t.kept_max);
  };
  for (const auto& [type, t] : by_type) row(type, t);
  row("all", all);
  std::printf(
      "kept %d of %d candidates (%.1f%%; %d had no acceptable draw); %d kept (%.1f%%) score "
      "below 1; selection took %.1f s; scores in %s/selection.csv\n",
      all.kept, all.candidates, 100.0 * all.kept / std::max(1, all.candidates),
      all.candidates - all.scored, all.kept_below_one,
      100.0 * all.kept_below_one / std::max(1, all.kept), result.selection_seconds, out.c_str());
}

int RunGenerate(const std::string& suite, std::string out, int threads, int count) {
  const SuiteSpec spec = BuiltinSuite(suite);
  if (out.empty()) out = "data/suites/" + suite;
  std::filesystem::create_directories(out);
  SuiteRunOptions options;
  options.threads = threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency());
  options.count = count;
  if (spec.pool_factor > 1) options.scorer = IdmPlannerScore;
  options.sink = [&out](const GeneratedScenario& g) {
    WriteScenario(g.scenario, out + "/" + g.scenario.id + ".json.gz");
  };
  const auto start = std::chrono::steady_clock::now();
  options.progress = [start](int done, int total) { PrintProgress(done, total, start); };
  std::cerr << "generating suite '" << suite << "' (seed " << spec.seed << ") into " << out
            << " with " << options.threads << " threads"
            << (spec.pool_factor > 1 ? ": scoring " + std::to_string(spec.pool_factor) +
                                           "x candidates with the IDM planner first"
                                     : "")
            << "\n";
  const SuiteRunResult result = GenerateSuite(spec, options);
  std::vector<std::string> files;
  for (const std::string& id : result.ids) files.push_back(id + ".json.gz");
  WriteSuiteIndex(out, suite, spec.seed, files);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (spec.pool_factor > 1) ReportSelection(out, result);
  std::cout << result.ids.size() << " scenarios written to " << out << " in " << seconds << " s ("
            << result.attempts << " draws, " << options.threads << " threads)\n";
  for (const std::string& f : result.failures) std::cout << "failed: " << f << "\n";
  return result.failures.empty() ? 0 : 1;
}

int RunList(const std::string& dir) {
  for (const std::string& file : ListSuiteFiles(dir)) {
    const Scenario sc = ReadScenario(file);
    std::cout << sc.id << "  " << sc.type << "  agents " << sc.agents.size()
              << (sc.HasTag("imperfect_expert") ? "  imperfect_expert" : "") << "\n";
  }
  return 0;
}

// The nuPlan metrics whose expert-log violations `stats` counts (a violation: value < 1).
// progress_along_route is left out: it is the ratio of the replayed log's progress to the expert's
// own, below 1 by the controller's tracking lag alone, so `stats` prints its mean instead.
bool CountsViolations(const MetricField& m) {
  return std::string(m.name) != "progress_along_route";
}
constexpr int kNumMetrics = kMetricFields.size();

// What `stats` learns from one scenario file.
struct FileStats {
  std::string type, error;
  int agents = 0;
  double mean_speed = 0.0, max_speed = 0.0;
  bool imperfect = false, evaluated = false, any = false;
  bool violated[kNumMetrics] = {};
  double progress = 1.0;  // progress_along_route
};

FileStats StatsOf(const std::string& file, bool metrics) {
  FileStats f;
  try {
    const Scenario sc = ReadScenario(file);
    f.type = sc.type;
    f.agents = static_cast<int>(sc.agents.size());
    f.imperfect = sc.HasTag("imperfect_expert");
    if (!sc.has_expert_log()) return f;
    double sum = 0.0;
    for (int k = sc.start_frame(); k < sc.num_frames; ++k) {
      sum += sc.expert_log[k].vx;
      f.max_speed = std::max(f.max_speed, sc.expert_log[k].vx);
    }
    f.mean_speed = sum / std::max(1, sc.num_frames - sc.start_frame());
    if (!metrics) return f;
    // The expert log replayed through the controller in non-reactive closed loop.
    LogReplayPlanner planner;
    const MetricScores s =
        Simulator().RunAndEvaluate(sc, planner, SimulationMode::kNonReactive).scores;
    f.evaluated = true;
    f.progress = s.progress_along_route;
    for (int m = 0; m < kNumMetrics; ++m) {
      f.violated[m] = CountsViolations(kMetricFields[m]) && s.*kMetricFields[m].value < 1.0;
      f.any = f.any || f.violated[m];
    }
  } catch (const std::exception& e) {
    f.error = e.what();
  }
  return f;
}

int RunStats(const std::string& dir, bool metrics, int threads) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<std::string> files = ListSuiteFiles(dir);
  std::vector<FileStats> stats(files.size());
  ParallelFor(
      static_cast<int>(files.size()), threads,
      [&](int i) { stats[i] = StatsOf(files[i], metrics); },
      [start](int done, int total) { PrintProgress(done, total, start); });
  struct TypeStats {
    int n = 0, imperfect = 0, evaluated = 0, violating = 0;
    double agents = 0.0, mean_speed = 0.0, max_speed = 0.0;
  };
  std::map<std::string, TypeStats> by_type;
  // Violations per metric over all evaluated logs [0] and over the perfect (untagged) ones [1].
  int violated[2][kNumMetrics] = {}, any[2] = {}, evaluated[2] = {}, errors = 0;
  double progress[2] = {};
  for (size_t i = 0; i < files.size(); ++i) {
    const FileStats& f = stats[i];
    if (!f.error.empty()) {
      std::printf("error: %s: %s\n", files[i].c_str(), f.error.c_str());
      ++errors;
      continue;
    }
    TypeStats& t = by_type[f.type];
    ++t.n;
    t.agents += f.agents;
    t.mean_speed += f.mean_speed;
    t.max_speed = std::max(t.max_speed, f.max_speed);
    t.imperfect += f.imperfect ? 1 : 0;
    if (!f.evaluated) continue;
    ++t.evaluated;
    t.violating += f.any ? 1 : 0;
    for (int g = 0; g < (f.imperfect ? 1 : 2); ++g) {
      ++evaluated[g];
      any[g] += f.any ? 1 : 0;
      progress[g] += f.progress;
      for (int m = 0; m < kNumMetrics; ++m) violated[g][m] += f.violated[m] ? 1 : 0;
    }
  }
  std::printf("%-56s %5s %8s %10s %9s %9s %10s\n", "type", "n", "agents", "mean v", "max v",
              "imperf.", metrics ? "violating" : "");
  int total = 0;
  for (const auto& [type, t] : by_type) {
    char share[32] = "";
    if (metrics)
      std::snprintf(share, sizeof(share), "%.1f%%", 100.0 * t.violating / std::max(1, t.evaluated));
    std::printf("%-56s %5d %8.1f %10.2f %9.2f %9d %10s\n", type.c_str(), t.n, t.agents / t.n,
                t.mean_speed / t.n, t.max_speed, t.imperfect, share);
    total += t.n;
  }
  std::printf("%d scenarios in %zu types (%d unreadable)\n", total, by_type.size(), errors);
  if (metrics) {
    std::printf(
        "expert logs violating each nuPlan metric (log replay through the controller, "
        "non-reactive; a violation is a value < 1):\n");
    std::printf("  %-30s %16s %22s\n", "metric", "all logs", "untagged experts");
    auto line = [&](const char* name, int all, int perfect) {
      std::printf("  %-30s %6d (%5.1f%%) %12d (%5.1f%%)\n", name, all,
                  100.0 * all / std::max(1, evaluated[0]), perfect,
                  100.0 * perfect / std::max(1, evaluated[1]));
    };
    for (int m = 0; m < kNumMetrics; ++m) {
      if (CountsViolations(kMetricFields[m])) {
        line(kMetricFields[m].name, violated[0][m], violated[1][m]);
      }
    }
    line("any", any[0], any[1]);
    std::printf("  %-30s mean %.4f %17s %.4f\n", "progress_along_route",
                progress[0] / std::max(1, evaluated[0]), "mean",
                progress[1] / std::max(1, evaluated[1]));
    std::printf("  (%d logs evaluated, %d of them untagged)\n", evaluated[0], evaluated[1]);
  }
  std::printf("stats took %.1f s with %d threads\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
              threads);
  return errors;
}

}  // namespace

void AddScenarioGenerateCommands(CLI::App& app) {
  CLI::App* group = GroupCommand(app, "scenarios", "Scenario files and suites");
  {
    CLI::App* cmd = group->add_subcommand("generate", "Generate a built-in procedural suite");
    auto suite = std::make_shared<std::string>();
    auto out = std::make_shared<std::string>();
    auto threads = std::make_shared<int>(0);
    auto count = std::make_shared<int>(0);
    std::string names;
    for (const std::string& name : BuiltinSuiteNames())
      names += (names.empty() ? "" : " | ") + name;
    cmd->add_option("--suite", *suite, names)->required();
    cmd->add_option("--out", *out, "output folder (default data/suites/NAME)");
    cmd->add_option("--threads", *threads, "worker threads (default: all cores)");
    cmd->add_option("--count", *count, "scenarios per type (default: the suite's)");
    cmd->callback([=] {
      const int rc = RunGenerate(*suite, *out, *threads, *count);
      if (rc != 0) throw CLI::RuntimeError(rc);
    });
  }
  {
    CLI::App* cmd = group->add_subcommand("list", "List the scenarios of a suite folder");
    auto dir = std::make_shared<std::string>();
    cmd->add_option("dir", *dir, "suite folder or index file")->required();
    cmd->callback([=] { RunList(*dir); });
  }
  {
    CLI::App* cmd =
        group->add_subcommand("stats", "Counts per type, agents, speeds, expert metric violations");
    auto dir = std::make_shared<std::string>();
    auto no_metrics = std::make_shared<bool>(false);
    auto threads = std::make_shared<int>(0);
    cmd->add_option("dir", *dir, "suite folder or index file")->required();
    cmd->add_flag("--no-metrics", *no_metrics,
                  "skip replaying the expert logs through the metrics");
    cmd->add_option("--threads", *threads, "worker threads (default: all cores)");
    cmd->callback([=] {
      const int n = *threads > 0 ? *threads : std::max(1u, std::thread::hardware_concurrency());
      if (RunStats(*dir, !*no_metrics, n) != 0) throw CLI::RuntimeError(1);
    });
  }
}

}  // namespace g2dp
