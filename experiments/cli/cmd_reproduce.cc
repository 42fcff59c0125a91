// `g2dp reproduce [--only NAME,...] [--threads N] [--quick]`: every committed experiment of
// experiments/ablations/ run (resuming what is already in runs/experiments/<name>), its rows
// committed as experiments/results/<name>.csv.gz (+ .provenance.json, + .diagnostics.csv.gz when
// the experiment records open-loop diagnostics), and every table block of
// the docs regenerated from them (README.md, docs/*.md: `<!-- experiment: <name> -->` blocks, see
// cmd_experiment.cc), and the `reproduce_cost` block (experiments/report/reproduce_cost.h: what
// every committed experiment's rows took, on two workers). Prints each experiment's wall time, so a
// reader knows what a table costs.
//
// --quick (CI): every experiment on one scenario of a small generated suite (val, one scenario
// per type, in runs/quick/suite), NR only, its baseline and one other variant; rows and tables go
// to runs/quick/, nothing committed is touched. It shows that every experiment file parses, every
// planner it names builds and drives, and every table renders.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "core/provenance.h"
#include "experiments/cli/commands.h"
#include "experiments/report/diagnostics_report.h"
#include "experiments/report/experiment_report.h"
#include "experiments/report/reproduce_cost.h"
#include "experiments/sweep/experiment_runner.h"
#include "experiments/sweep/progress.h"
#include "experiments/sweep/run_provenance.h"
#include "scenarios/scenario_io.h"
#include "scenarios/suites.h"

namespace g2dp {
namespace {

namespace fs = std::filesystem;

struct ReproduceArgs {
  std::vector<std::string> only;
  int threads = 0;
  bool quick = false;
};

std::vector<std::string> ExperimentFiles(const std::vector<std::string>& only) {
  std::vector<std::string> files;
  for (const fs::directory_entry& e : fs::directory_iterator("experiments/ablations")) {
    if (e.path().extension() != ".yaml") continue;
    const std::string name = e.path().stem().string();
    if (only.empty() || std::find(only.begin(), only.end(), name) != only.end()) {
      files.push_back(e.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw std::invalid_argument("reproduce: no experiment selected");
  return files;
}

// val with one scenario per type, generated once into `dir`.
std::string QuickSuite(const std::string& dir, int threads) {
  if (fs::exists(fs::path(dir) / "index.json")) return dir;
  fs::create_directories(dir);
  const SuiteSpec spec = BuiltinSuite("val");
  SuiteRunOptions options;
  options.threads = threads;
  options.count = 1;
  options.sink = [&dir](const GeneratedScenario& g) {
    WriteScenario(g.scenario, dir + "/" + g.scenario.id + ".json.gz");
  };
  const SuiteRunResult result = GenerateSuite(spec, options);
  std::vector<std::string> files;
  for (const std::string& id : result.ids) files.push_back(id + ".json.gz");
  WriteSuiteIndex(dir, "quick", spec.seed, files);
  return dir;
}

// The quick form of `e`: one scenario of the quick suite, NR, the baseline and one other variant.
Experiment Quick(Experiment e, const std::string& suite) {
  e.suites = {suite};
  e.modes = {"nr"};
  e.seeds = {e.seeds.front()};
  e.stride = 1;
  e.limit = 1;
  std::vector<ExperimentVariant> kept = {e.Variant(e.baseline)};
  for (const ExperimentVariant& v : e.variants) {
    if (v.label != e.baseline && kept.size() < 2) kept.push_back(v);
  }
  e.variants = kept;
  return e;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Rewrites every `<!-- experiment: name -->` block of the docs whose experiment has rows in
// `results`; returns the blocks rewritten.
int UpdateDocs(const std::vector<Experiment>& experiments, const std::string& results) {
  std::vector<std::string> docs = {"README.md"};
  for (const fs::directory_entry& e : fs::directory_iterator("docs")) {
    if (e.path().extension() == ".md") docs.push_back(e.path().string());
  }
  int updated = 0;
  for (const std::string& doc : docs) {
    std::string text = ReadText(doc);
    const std::string original = text;
    for (const Experiment& e : experiments) {
      if (!HasExperimentBlock(text, e.name)) continue;
      const std::vector<ExperimentRow> rows =
          ReadExperimentRows(results + "/" + e.name + ".csv.gz");
      const std::string table =
          ExperimentReport(rows, e.Labels(), e.baseline, ReportOptionsOf(e)) +
          DiagnosticsReport(rows, ReadDiagnostics(results + "/" + e.name + ".diagnostics.csv.gz"),
                            e.Labels(), ReportOptionsOf(e), e.baseline);
      text = WithExperimentBlock(text, e.name, table, doc);
      ++updated;
    }
    if (HasExperimentBlock(text, "reproduce_cost")) {
      text = WithExperimentBlock(
          text, "reproduce_cost",
          ReproduceCostTable(CommittedCosts("experiments/ablations", results), 2), doc);
    }
    if (text != original) std::ofstream(doc) << text;
  }
  return updated;
}

void Reproduce(const ReproduceArgs& args) {
  const int threads = args.threads > 0
                          ? args.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const std::string root = args.quick ? "runs/quick" : "runs/experiments";
  const std::string results = args.quick ? "runs/quick/results" : "experiments/results";
  const std::string quick_suite = args.quick ? QuickSuite("runs/quick/suite", threads) : "";
  std::vector<Experiment> done;
  std::ostringstream timing;
  for (const std::string& file : ExperimentFiles(args.only)) {
    Experiment e = ReadExperiment(file);
    if (args.quick) e = Quick(e, quick_suite);
    RunOptions options;
    options.out_dir = root + "/" + e.name;
    options.threads = threads;
    const RunSummary s = RunExperiment(e, options);
    const std::vector<ExperimentRow> rows = MergeShardRows(options.out_dir);
    WriteExperimentRows(results + "/" + e.name + ".csv.gz", rows);
    MergeDiagnosticsFiles(options.out_dir, results + "/" + e.name + ".diagnostics.csv.gz");
    const nlohmann::json provenance = MergedProvenance(options.out_dir);  // shards' runs too
    if (!provenance.is_null()) {
      std::ofstream(results + "/" + e.name + ".provenance.json") << provenance.dump(2) << "\n";
    }
    std::cout << "## " << e.name << " (" << e.description << ")\n\n"
              << ExperimentReport(rows, e.Labels(), e.baseline, ReportOptionsOf(e));
    timing << "| " << e.name << " | " << s.jobs << " | " << s.ran << " | " << s.failed << " | "
           << Progress::Clock(s.wall_s) << " |\n";
    done.push_back(e);
  }
  std::cout << "| experiment | jobs | run now | failed | wall time (" << threads
            << " workers) |\n|---|---:|---:|---:|---:|\n"
            << timing.str();
  if (!args.quick) std::cout << "doc blocks updated: " << UpdateDocs(done, results) << "\n";
}

}  // namespace

void AddReproduceCommand(CLI::App& app) {
  auto args = std::make_shared<ReproduceArgs>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce", "Run every committed experiment, commit its rows, regenerate the doc tables");
  cmd->add_option("--only", args->only, "experiment names (default: all)")->delimiter(',');
  cmd->add_option("--threads", args->threads, "parallel workers (0: all cores)");
  cmd->add_flag("--quick", args->quick,
                "one scenario, two variants per experiment, into runs/quick (CI)");
  cmd->callback([args] { Reproduce(*args); });
}

}  // namespace g2dp
