// `g2dp scenarios generate | list | stats`: the procedural suites (scenarios/suites.h).
//
//   g2dp scenarios generate --suite val [--out data/suites/val] [--threads 2] [--count 5]
//   g2dp scenarios list data/suites/val
//   g2dp scenarios stats data/suites/val
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <thread>

#include "evaluation/baseline_planners.h"
#include "evaluation/simulator.h"
#include "experiments/commands.h"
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

// True when the expert log (replayed through the controller) misses any nuPlan metric.
bool ExpertViolates(const Scenario& scenario, std::string* which) {
  LogReplayPlanner planner;
  const Simulator simulator;
  const MetricScores s =
      simulator.RunAndEvaluate(scenario, planner, SimulationMode::kNonReactive).scores;
  const std::pair<const char*, double> metrics[] = {{"collisions", s.no_at_fault_collisions},
                                                    {"drivable", s.drivable_area_compliance},
                                                    {"direction", s.driving_direction_compliance},
                                                    {"progress", s.making_progress},
                                                    {"ttc", s.ttc_within_bound},
                                                    {"speed_limit", s.speed_limit_compliance},
                                                    {"comfort", s.comfort}};
  for (const auto& [name, value] : metrics) {
    if (value < 1.0) {
      *which = name;
      return true;
    }
  }
  return false;
}

void PrintProgress(int done, int total, std::chrono::steady_clock::time_point start) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double eta = done > 0 ? elapsed * (total - done) / done : 0.0;
  std::fprintf(stderr, "\r  %d / %d scenarios, %.0f s elapsed, ETA %.0f s   ", done, total, elapsed,
               eta);
  if (done == total) std::fprintf(stderr, "\n");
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
            << " with " << options.threads << " threads\n";
  const SuiteRunResult result = GenerateSuite(spec, options);
  std::vector<std::string> files;
  for (const std::string& id : result.ids) files.push_back(id + ".json.gz");
  WriteSuiteIndex(out, suite, spec.seed, files);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << result.ids.size() << " scenarios written to " << out << " in " << seconds << " s ("
            << result.attempts << " draws)\n";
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

int RunStats(const std::string& dir, bool metrics) {
  struct TypeStats {
    int n = 0;
    double agents = 0.0, mean_speed = 0.0, max_speed = 0.0;
    int imperfect = 0, violating = 0;
  };
  std::map<std::string, TypeStats> by_type;
  std::map<std::string, int> violated;
  const std::vector<std::string> files = ListSuiteFiles(dir);
  for (const std::string& file : files) {
    const Scenario sc = ReadScenario(file);
    TypeStats& t = by_type[sc.type];
    ++t.n;
    t.agents += sc.agents.size();
    double sum = 0.0, vmax = 0.0;
    for (int k = sc.start_frame(); k < sc.num_frames && sc.has_expert_log(); ++k) {
      sum += sc.expert_log[k].vx;
      vmax = std::max(vmax, sc.expert_log[k].vx);
    }
    t.mean_speed += sum / std::max(1, sc.num_frames - sc.start_frame());
    t.max_speed = std::max(t.max_speed, vmax);
    t.imperfect += sc.HasTag("imperfect_expert") ? 1 : 0;
    std::string which;
    if (metrics && sc.has_expert_log() && ExpertViolates(sc, &which)) {
      ++t.violating;
      ++violated[which];
    }
  }
  std::printf("%-56s %5s %8s %10s %9s %9s %10s\n", "type", "n", "agents", "mean v", "max v",
              "imperf.", metrics ? "violating" : "");
  int total = 0, total_violating = 0;
  for (const auto& [type, t] : by_type) {
    std::printf("%-56s %5d %8.1f %10.2f %9.2f %9d %10s\n", type.c_str(), t.n, t.agents / t.n,
                t.mean_speed / t.n, t.max_speed, t.imperfect,
                metrics ? std::to_string(t.violating).c_str() : "");
    total += t.n;
    total_violating += t.violating;
  }
  std::printf("%d scenarios in %zu types\n", total, by_type.size());
  if (metrics) {
    std::printf("expert logs violating any nuPlan metric (log replay, non-reactive): %d (%.1f%%)\n",
                total_violating, 100.0 * total_violating / std::max(1, total));
    for (const auto& [name, n] : violated)
      std::printf("  first violated: %-12s %d\n", name.c_str(), n);
  }
  return 0;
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
    cmd->add_option("--suite", *suite, "train | val | hard | interplan")->required();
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
    cmd->add_option("dir", *dir, "suite folder or index file")->required();
    cmd->add_flag("--no-metrics", *no_metrics,
                  "skip replaying the expert logs through the metrics");
    cmd->callback([=] { RunStats(*dir, !*no_metrics); });
  }
}

}  // namespace g2dp
