// `g2dp simulate --suite PATH|NAME --planner NAME [--refiner NAME] --mode nr,r [--threads N]
// [--out DIR] [--limit N] [--config FILE] [--save-logs] [key=value ...]`: closed-loop evaluation
// of a planner on a scenario suite in parallel workers. One CSV row per (scenario, mode) is
// appended as soon as it finishes, so an interrupted run resumes by skipping the rows already
// there; a scenario that throws becomes a "failed" row with its error. Overrides address the
// config tree {planner: <planner options>, simulator: <SimulatorOptions>, refiner: <refiner>},
// e.g. planner.idm.target_velocity=8 or refiner.pdm.speed_fractions=[0.5,1.0].
//
// Refinement ("+ref."): `--refiner pdm` (or `refiner.type=pdm`) wraps the planner in a
// RefinedPlanner (experiments/assembly/refined_planner.h) whose refiner options come from
// experiments/configs/refine_<name>.yaml with the config's `refiner` section merged over it, and
// whose energy terms come from `refiner.energy` (experiments/assembly/refined_planner.h). The rows,
// the result folder and the summary table name the pair, e.g. planner "idm+pdm".
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "core/provenance.h"
#include "evaluation/simulator.h"
#include "experiments/assembly/planner_registry.h"
#include "experiments/assembly/refined_planner.h"
#include "experiments/cli/commands.h"
#include "experiments/report/experiment_rows.h"
#include "experiments/report/result_table.h"
#include "experiments/report/statistics.h"
#include "experiments/sweep/progress.h"
#include "scenarios/scenario_io.h"

namespace g2dp {
namespace {

namespace fs = std::filesystem;

struct SimulateArgs {
  std::string suite;
  std::string planner;
  std::string refiner;
  std::string modes = "nr,r";
  int threads = 0;
  std::string out;
  int limit = 0;
  std::string config;
  bool save_logs = false;
  std::vector<std::string> overrides;
  std::string command_line;
};

std::vector<SimulationMode> ParseModes(const std::string& text) {
  std::vector<SimulationMode> modes;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) modes.push_back(StringToSimulationMode(item));
  }
  if (modes.empty()) throw std::invalid_argument("--mode lists no mode (use nr, r or nr,r)");
  return modes;
}

ConfigNode BuildConfig(const SimulateArgs& args) {
  ConfigNode root = args.config.empty() ? ConfigNode::FromString("{}", "<command line>")
                                        : ConfigNode::FromFile(args.config);
  root.ApplyOverrides(args.overrides);
  const std::vector<std::string> known = {"planner", "simulator", "refiner"};
  for (const std::string& key : root.Keys()) {
    if (key != "planner" && key != "simulator" && key != "refiner") {
      throw ConfigError(root.Where(key) + " is not a known section" + DidYouMean(key, known) +
                        "; known: planner, simulator, refiner");
    }
  }
  return root;
}

ResultRow FailedRow(const std::string& id, const std::string& mode, const std::string& planner,
                    const std::string& error) {
  ResultRow row;
  row.scenario_id = id;
  row.mode = mode;
  row.planner = planner;
  row.status = "failed";
  row.error = error;
  row.scores = MetricScores{};
  row.scores.score = 0.0;
  return row;
}

void RunSimulate(const SimulateArgs& args) {
  const std::string suite_path = ResolveSuitePath(args.suite);
  std::vector<std::string> files = ListSuiteFiles(suite_path);
  if (args.limit > 0 && static_cast<int>(files.size()) > args.limit) files.resize(args.limit);
  const std::vector<SimulationMode> modes = ParseModes(args.modes);
  const ConfigNode config = BuildConfig(args);
  const SimulatorOptions sim_options = ReadOptions<SimulatorOptions>(config.Child("simulator"));
  const PlannerRegistry registry = BuiltinPlannerRegistry();
  const ConfigNode planner_config = config.Child("planner");
  const ConfigNode refiner_config = RefinerConfig(args.refiner, config.Child("refiner"));
  const std::string refiner_name = refiner_config.yaml()["type"].as<std::string>();
  const std::string planner_name =
      refiner_name == "none" ? args.planner : args.planner + "+" + refiner_name;
  auto make_planner = [&]() {
    return WrapWithRefiner(registry.Create(args.planner, planner_config), refiner_config);
  };
  make_planner();  // fails early on a bad name or config

  const std::string suite_name = fs::path(suite_path).filename().string();
  const fs::path out_dir = args.out.empty()
                               ? fs::path("results") / (suite_name + "_" + planner_name)
                               : fs::path(args.out);
  fs::create_directories(out_dir);
  if (args.save_logs) fs::create_directories(out_dir / "logs");
  const std::string csv_path = (out_dir / "results.csv").string();
  // A run killed mid-write leaves at most a torn last line: drop it, rerun that scenario.
  if (RepairTornLastLine(csv_path)) std::cerr << csv_path << ": removed a torn last row\n";
  std::set<std::pair<std::string, std::string>> done;
  for (const ResultRow& row : ReadResultCsv(csv_path)) done.insert({row.scenario_id, row.mode});
  const bool fresh = !fs::exists(csv_path);
  std::ofstream csv(csv_path, std::ios::app);
  if (!csv) throw std::runtime_error("cannot write " + csv_path);
  if (fresh) csv << CsvHeader() << "\n" << std::flush;
  {
    YAML::Node resolved;
    resolved["suite"] = suite_path;
    resolved["planner_name"] = planner_name;
    resolved["modes"] = args.modes;
    resolved["planner"] = config.Child("planner").yaml();
    resolved["refiner_source"] = refiner_config.source();
    resolved["refiner"] = refiner_config.yaml();
    resolved["simulator"] = WriteOptions(sim_options);
    std::ofstream prov((out_dir / "provenance.json").string());
    prov << ProvenanceJson(CurrentProvenance(args.command_line), YAML::Dump(resolved)).dump(2)
         << "\n";
  }

  const int threads =
      args.threads > 0 ? args.threads : std::max(1u, std::thread::hardware_concurrency());
  std::atomic<size_t> next{0};
  std::mutex mutex;
  std::mutex create_mutex;
  const size_t total = files.size();
  Progress progress("simulate " + planner_name, total);
  const Simulator simulator(sim_options);
  std::vector<double> call_ms;  // every planning call of this run, for the latency summary
  auto record = [&](const ResultRow& row) {
    std::lock_guard<std::mutex> lock(mutex);
    const std::string line = CsvRow(row) + "\n";  // one write per row: a kill tears at most one
    csv.write(line.data(), static_cast<std::streamsize>(line.size()));
    csv.flush();
  };
  auto worker = [&]() {
    for (size_t i = next++; i < total; i = next++) {
      const std::string stem = fs::path(files[i]).filename().string();
      Scenario scenario;
      std::string read_error;
      try {
        scenario = ReadScenario(files[i]);
      } catch (const std::exception& e) {
        read_error = e.what();
      }
      const std::string id = read_error.empty() ? scenario.id : stem;
      for (SimulationMode mode : modes) {
        const std::string mode_name = SimulationModeToString(mode);
        if (done.count({id, mode_name})) continue;
        if (!read_error.empty()) {
          record(FailedRow(id, mode_name, planner_name, read_error));
          continue;
        }
        const auto start = std::chrono::steady_clock::now();
        try {
          std::unique_ptr<Planner> planner;
          {  // yaml-cpp nodes are not safe to read from several threads at once
            std::lock_guard<std::mutex> lock(create_mutex);
            planner = make_planner();
          }
          const SimulationResult result = simulator.RunAndEvaluate(scenario, *planner, mode);
          ResultRow row;
          row.scenario_id = id;
          row.scenario_type = scenario.type;
          row.mode = mode_name;
          row.planner = planner_name;
          row.scores = result.scores;
          row.planner_ms = 1e3 * result.log.MeanPlannerSeconds();
          {
            std::lock_guard<std::mutex> lock(mutex);
            for (const SimulationStep& step : result.log.steps) {
              call_ms.push_back(1e3 * step.planner_seconds);
            }
          }
          row.wall_s =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          if (args.save_logs) {
            WriteSimulationLog(result.log,
                               (out_dir / "logs" / (id + "_" + mode_name + ".json.gz")).string());
          }
          record(row);
        } catch (const std::exception& e) {
          ResultRow row = FailedRow(id, mode_name, planner_name, e.what());
          row.scenario_type = scenario.type;
          record(row);
        }
      }
      progress.Done();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::min<int>(threads, std::max<size_t>(1, total)); ++t)
    pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  csv.close();
  progress.Finish();

  const std::vector<ResultRow> rows = ReadResultCsv(csv_path);
  const std::string table = MarkdownScoreTable(rows, suite_name) + MarkdownBreakdown(rows);
  std::ofstream((out_dir / "summary.md").string()) << table;
  std::cout << table << "\n"
            << PlannerLatencyLine(call_ms, threads) << "\nresults: " << csv_path << "\n";
}

}  // namespace

void AddSimulateCommand(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "simulate", "Closed-loop evaluation of a planner on a suite (nuPlan metrics, NR and R)");
  cmd->add_option("--suite", args->suite, "suite folder / index file, or a name under data/suites")
      ->required();
  cmd->add_option("--planner", args->planner, "planner name (log_replay, idm, ...)")->required();
  cmd->add_option("--refiner", args->refiner,
                  "post-hoc refiner (none, pdm, ipopt, nlopt); options from "
                  "experiments/configs/refine_<name>.yaml, then refiner.* overrides");
  cmd->add_option("--mode", args->modes, "comma-separated modes: nr, r")->capture_default_str();
  cmd->add_option("--threads", args->threads, "parallel workers (0: all cores)");
  cmd->add_option("--out", args->out,
                  "output folder (default results/<suite>_<planner>[+<refiner>])");
  cmd->add_option("--limit", args->limit, "only the first N scenarios (0: all)");
  cmd->add_option("--config", args->config, "YAML with planner:, simulator: and refiner: sections");
  cmd->add_flag("--save-logs", args->save_logs, "write each SimulationLog to <out>/logs");
  cmd->add_option("overrides", args->overrides, "dotted key=value config overrides");
  cmd->callback([args, cmd] {
    // The parsed command, for provenance.json (CLI11 keeps no copy of the raw arguments).
    args->command_line = "g2dp simulate";
    for (const CLI::Option* option : cmd->get_options()) {
      if (option->count() == 0) continue;
      const std::string name = option->get_name();
      if (option->get_type_size() == 0) {  // a flag
        args->command_line += " " + name;
        continue;
      }
      const bool positional = name.rfind("-", 0) != 0;
      for (const std::string& value : option->results()) {
        args->command_line += (positional ? " " : " " + name + " ") + value;
      }
    }
    RunSimulate(*args);
  });
}

}  // namespace g2dp
