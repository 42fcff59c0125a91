// `g2dp experiment run | merge | report | cost | slurm`: experiments as config (experiments/sweep),
// their rows, and tables with confidence intervals (experiments/report).
//
//   g2dp experiment run experiments/ablations/guidance_modality.yaml [--threads 2] [--shard 1/4]
//   g2dp experiment run FILE.yaml --resume-from experiments/results/<name>.csv.gz
//       --rerun suite=tafbw              # go on from committed rows; the selected ones run again
//   g2dp experiment merge runs/experiments/guidance_modality            # shards -> one file
//                                                    (and their diagnostics -> one file beside it)
//   g2dp experiment report experiments/ablations/guidance_modality.yaml [--failed exclude]
//   g2dp experiment report FILE.yaml --baseline "G2DP unguided"   # deltas against another variant
//   g2dp experiment report FILE.yaml --update README.md   # rewrite the table block in a doc
//   g2dp experiment report FILE.yaml --check README.md    # exit 1 when the block differs
//   g2dp experiment cost [--workers 2] [--update README.md | --check README.md]
//                                         # what each committed experiment's rows took to run
//   g2dp experiment status FILE.yaml [--workers 2]       # rows done per variant and suite, and
//                                                         # what the rest will take
//   g2dp experiment slurm FILE.yaml --shards 8            # sbatch array + dependent merge job
//
// Rows of a run land in runs/experiments/<name>/ (rows.csv or rows.shard-K-of-N.csv); the
// committed rows of an experiment are experiments/results/<name>.csv.gz (merge --out), which
// `report` reads by default when present (else the run folder's files, shards included, so a
// running experiment can be read). A doc embeds a report between the lines
// `<!-- experiment: <name> -->` and `<!-- /experiment: <name> -->`.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "experiments/cli/commands.h"
#include "experiments/report/diagnostics_report.h"
#include "experiments/report/experiment_report.h"
#include "experiments/report/reproduce_cost.h"
#include "experiments/sweep/experiment_runner.h"
#include "experiments/sweep/experiment_status.h"
#include "experiments/sweep/progress.h"
#include "experiments/sweep/run_provenance.h"
#include "experiments/sweep/run_seed.h"
#include "scenarios/scenario_io.h"

namespace g2dp {
namespace {

namespace fs = std::filesystem;

std::string DefaultRunDir(const Experiment& e) { return "runs/experiments/" + e.name; }
std::string CommittedRows(const Experiment& e) {
  return "experiments/results/" + e.name + ".csv.gz";
}

std::string CommittedDiagnostics(const Experiment& e) {
  return "experiments/results/" + e.name + ".diagnostics.csv.gz";
}

struct RunArgs {
  std::string file, out, shard = "1/1", resume_from;
  std::vector<std::string> rerun;
  int threads = 0;
};

// --resume-from / --rerun: the run folder seeded from rows run elsewhere (run_seed.h).
void SeedFromRows(const RunArgs& args, const Experiment& e, const RunOptions& options) {
  if (args.resume_from.empty()) {
    if (!args.rerun.empty()) throw std::invalid_argument("--rerun needs --resume-from");
    return;
  }
  std::vector<RowSelector> rerun;
  for (const std::string& text : args.rerun) rerun.push_back(RowSelector::Parse(text));
  const std::vector<std::string> labels = e.Labels();
  const auto has = [](const std::vector<std::string>& v, const std::string& x) {
    return std::find(v.begin(), v.end(), x) != v.end();
  };
  const RowBelongs belongs = [&](const ExperimentRow& row) {
    return has(labels, row.variant) && has(e.suites, row.suite) && has(e.modes, row.row.mode);
  };
  const SeedSummary s = SeedRunFolder(options.out_dir, args.resume_from, rerun, belongs);
  std::cout << "seeded " << options.out_dir << " with " << s.copied << " rows of "
            << args.resume_from << " (" << s.left_to_rerun << " left to rerun, " << s.already_there
            << " already there, " << s.foreign << " of variants, suites or modes that " << e.name
            << " lacks" << (s.provenance_copied ? "; its provenance copied" : "") << ")\n";
}

void Run(const RunArgs& args) {
  const Experiment e = ReadExperiment(args.file);
  RunOptions options;
  options.out_dir = args.out.empty() ? DefaultRunDir(e) : args.out;
  options.threads = args.threads;
  options.shard = Shard::Parse(args.shard);
  SeedFromRows(args, e, options);
  const RunSummary s = RunExperiment(e, options);
  std::cout << "experiment " << e.name << " shard " << options.shard.ToString() << ": " << s.jobs
            << " jobs, " << s.skipped << " already done, " << s.ran << " run (" << s.failed
            << " failed) in " << Progress::Clock(s.wall_s)
            << (s.repaired ? "; a torn last row was removed" : "") << "\nrows: " << s.rows_path
            << "\n";
}

struct MergeArgs {
  std::string dir, out;
};

void Merge(const MergeArgs& args) {
  const std::vector<ExperimentRow> rows = MergeShardRows(args.dir);
  const std::string out =
      args.out.empty() ? (fs::path(args.dir) / "merged.csv.gz").string() : args.out;
  WriteExperimentRows(out, rows);
  std::cout << "merged " << rows.size() << " rows into " << out << "\n";
  const nlohmann::json provenance = MergedProvenance(args.dir);
  if (!provenance.is_null()) {
    std::ofstream(ProvenanceBeside(out)) << provenance.dump(2) << "\n";
    std::cout << "merged the provenance of " << provenance["runs"].size() << " runs into "
              << ProvenanceBeside(out) << "\n";
  }
  const std::string diagnostics = DiagnosticsBeside(out);
  const size_t lines = MergeDiagnosticsFiles(args.dir, diagnostics);
  if (lines > 0)
    std::cout << "merged " << lines << " diagnostics lines into " << diagnostics << "\n";
}

struct ReportArgs {
  std::string file, rows, failed = "zero", update, check, baseline;
};

// The rows to report: --rows (a rows file, or a run folder), else the committed rows, else the run
// folder's. A run folder's rows are all its files joined (rows.csv and every shard's), so a sharded
// run can be read while it runs.
std::string Report(const ReportArgs& args, const Experiment& e) {
  std::string rows_path = args.rows;
  if (rows_path.empty()) {
    rows_path = fs::exists(CommittedRows(e)) ? CommittedRows(e) : DefaultRunDir(e);
  }
  const bool folder = fs::is_directory(rows_path);
  if (!fs::exists(rows_path) || (folder && RunFolderFiles(rows_path, "rows", ".csv").empty())) {
    throw std::runtime_error("experiment " + e.name + ": no rows at " + rows_path +
                             " (run `g2dp experiment run " + e.source + "` first)");
  }
  ReportOptions options = ReportOptionsOf(e);
  options.failures = StringToFailurePolicy(args.failed);
  const std::vector<ExperimentRow> rows =
      folder ? MergeShardRows(rows_path) : ReadExperimentRows(rows_path);
  // Diagnostics beside the rows: the committed <name>.diagnostics.csv.gz, or the run folder's.
  const DiagnosticsByKey diagnostics =
      rows_path == CommittedRows(e)
          ? ReadDiagnostics(CommittedDiagnostics(e))
          : ReadDiagnosticsDir(folder ? rows_path : fs::path(rows_path).parent_path().string());
  return ExperimentReport(rows, e.Labels(), e.baseline, options) +
         DiagnosticsReport(rows, diagnostics, e.Labels(), options, e.baseline);
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Prints `content`, or compares it with (`check`) or writes it into (`update`) the
// `<!-- experiment: block -->` block of a Markdown file. A check that differs returns 1 and names
// the command (`mend_command --update FILE`) that rewrites the block.
int PrintOrMendBlock(const std::string& block, const std::string& content, const std::string& check,
                     const std::string& update, const std::string& mend_command) {
  if (check.empty() && update.empty()) {
    std::cout << content;
    return 0;
  }
  const std::string& doc = check.empty() ? update : check;
  const std::string text = ReadText(doc);
  const std::string mended = WithExperimentBlock(text, block, content, doc);
  if (!check.empty()) {
    if (mended != text) {
      std::cerr << doc << ": the " << block << " block differs from its committed rows; run `"
                << mend_command << " --update " << doc << "`\n";
      return 1;
    }
    std::cout << doc << ": the " << block << " block matches its rows\n";
    return 0;
  }
  std::ofstream(doc) << mended;
  std::cout << "updated the " << block << " block of " << doc << "\n";
  return 0;
}

int ReportCommand(const ReportArgs& args) {
  Experiment e = ReadExperiment(args.file);
  if (!args.baseline.empty()) {
    if (!args.update.empty() || !args.check.empty()) {
      throw std::invalid_argument(
          "--baseline cannot be combined with --update or --check: doc blocks use the file's "
          "baseline");
    }
    const std::vector<std::string> labels = e.Labels();
    if (std::find(labels.begin(), labels.end(), args.baseline) == labels.end()) {
      std::string known;
      for (const std::string& label : labels) known += (known.empty() ? "'" : ", '") + label + "'";
      throw std::invalid_argument("--baseline: experiment " + e.name + " has no variant '" +
                                  args.baseline + "' (variants: " + known + ")");
    }
    e.baseline = args.baseline;
  }
  return PrintOrMendBlock(e.name, Report(args, e), args.check, args.update,
                          "g2dp experiment report " + args.file);
}

struct CostArgs {
  int workers = 2;
  std::string update, check;
};

// The reproduce_cost block: what every committed experiment's rows took (reproduce_cost.h).
int CostCommand(const CostArgs& args) {
  const std::string table = ReproduceCostTable(
      CommittedCosts("experiments/ablations", "experiments/results"), args.workers);
  return PrintOrMendBlock("reproduce_cost", table, args.check, args.update,
                          "g2dp experiment cost --workers " + std::to_string(args.workers));
}

struct StatusArgs {
  std::string file, out;
  int workers = 2;
};

// How far the run folder is, and what the rest will take (experiment_status.h).
void Status(const StatusArgs& args) {
  const Experiment e = ReadExperiment(args.file);
  const std::string dir = args.out.empty() ? DefaultRunDir(e) : args.out;
  const std::vector<ExperimentJob> jobs = ExperimentJobs(
      e, [](const std::string& suite) { return ListSuiteFiles(ResolveSuitePath(suite)); });
  std::cout << "experiment " << e.name << ", rows of " << dir << "\n\n"
            << StatusReport(StatusOf(e, jobs, MergeShardRows(dir)), args.workers);
}

struct SlurmArgs {
  std::string file, out, partition, time = "04:00:00", binary;
  int shards = 4, cpus = 2;
};

void Slurm(const SlurmArgs& args) {
  const Experiment e = ReadExperiment(args.file);
  const std::string out = fs::absolute(args.out.empty() ? DefaultRunDir(e) : args.out).string();
  const std::string binary =
      fs::absolute(args.binary.empty() ? fs::read_symlink("/proc/self/exe") : fs::path(args.binary))
          .string();
  const std::string file = fs::absolute(args.file).string();
  const std::string root = fs::current_path().string();
  fs::create_directories(out);
  const std::string partition =
      args.partition.empty() ? "" : "#SBATCH --partition=" + args.partition + "\n";
  std::ofstream(out + "/job.sbatch")
      << "#!/bin/bash\n#SBATCH --job-name=g2dp-" << e.name << "\n#SBATCH --array=1-" << args.shards
      << "\n#SBATCH --cpus-per-task=" << args.cpus << "\n#SBATCH --time=" << args.time << "\n"
      << partition << "#SBATCH --output=" << out << "/slurm-%A_%a.log\n"
      << "# One shard of experiment " << e.name << " per array task; rerunning a task resumes it.\n"
      << "cd " << root << "\nexec " << binary << " experiment run " << file
      << " --shard ${SLURM_ARRAY_TASK_ID}/" << args.shards << " --threads " << args.cpus
      << " --out " << out << "\n";
  std::ofstream(out + "/merge.sbatch")
      << "#!/bin/bash\n#SBATCH --job-name=g2dp-" << e.name << "-merge\n#SBATCH --cpus-per-task=1\n"
      << "#SBATCH --time=00:10:00\n"
      << partition << "#SBATCH --output=" << out << "/slurm-merge-%j.log\ncd " << root << "\nexec "
      << binary << " experiment merge " << out << "\n";
  std::ofstream(out + "/submit.sh")
      << "#!/bin/bash\n# Submits the shards as one array job, then the merge once all succeeded.\n"
      << "set -euo pipefail\njob=$(sbatch --parsable " << out << "/job.sbatch)\n"
      << "sbatch --parsable --dependency=afterok:${job%%;*} " << out << "/merge.sbatch\n";
  fs::permissions(out + "/submit.sh", fs::perms::owner_all, fs::perm_options::add);
  std::cout << "wrote " << out << "/job.sbatch (" << args.shards << " shards), merge.sbatch, "
            << "submit.sh\nsubmit: bash " << out << "/submit.sh\n";
}

}  // namespace

void AddExperimentCommands(CLI::App& app) {
  CLI::App* group =
      GroupCommand(app, "experiment", "Experiments: run, merge, report, cost, status, slurm");

  auto run = std::make_shared<RunArgs>();
  CLI::App* cmd = group->add_subcommand("run", "Run (or resume) an experiment's jobs");
  cmd->add_option("file", run->file, "experiment file (experiments/ablations/*.yaml)")->required();
  cmd->add_option("--out", run->out, "rows folder (default runs/experiments/<name>)");
  cmd->add_option("--threads", run->threads, "parallel workers (0: all cores)");
  cmd->add_option("--shard", run->shard, "run only shard K of N (K/N)");
  cmd->add_option("--resume-from", run->resume_from,
                  "first copy the rows of this file (e.g. experiments/results/<name>.csv.gz) "
                  "that the run folder lacks, with their diagnostics");
  cmd->add_option("--rerun", run->rerun,
                  "rows of --resume-from to leave out so they run again: FIELD=VALUE[,...] over "
                  "variant, suite, mode, seed, scenario (repeatable)");
  cmd->callback([run] { Run(*run); });

  auto merge = std::make_shared<MergeArgs>();
  cmd = group->add_subcommand("merge",
                              "Join the shards' rows files (and provenance) of a run folder");
  cmd->add_option("dir", merge->dir, "run folder")->required();
  cmd->add_option("--out", merge->out, "merged rows (default <dir>/merged.csv.gz)");
  cmd->callback([merge] { Merge(*merge); });

  auto report = std::make_shared<ReportArgs>();
  cmd = group->add_subcommand("report", "Tables with 95 % intervals and paired deltas");
  cmd->add_option("file", report->file, "experiment file")->required();
  cmd->add_option("--rows", report->rows,
                  "rows file or run folder (default experiments/results/<name>.csv.gz, else "
                  "runs/experiments/<name>: all its rows files, shards included)");
  cmd->add_option("--failed", report->failed, "failed runs: zero (count as 0) | exclude")
      ->check(CLI::IsMember({"zero", "exclude"}));
  cmd->add_option("--update", report->update, "rewrite the experiment's block in this doc");
  cmd->add_option("--check", report->check, "exit 1 when the doc's block differs");
  cmd->add_option("--baseline", report->baseline,
                  "take the deltas against this variant instead of the file's baseline");
  cmd->callback([report] {
    const int code = ReportCommand(*report);
    if (code != 0) throw CLI::RuntimeError(code);
  });

  auto cost = std::make_shared<CostArgs>();
  cmd = group->add_subcommand("cost", "What every committed experiment's rows took to run");
  cmd->add_option("--workers", cost->workers, "workers the wall time is divided over")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--update", cost->update, "rewrite the doc's reproduce_cost block");
  cmd->add_option("--check", cost->check, "exit 1 when the doc's reproduce_cost block differs");
  cmd->callback([cost] {
    const int code = CostCommand(*cost);
    if (code != 0) throw CLI::RuntimeError(code);
  });

  auto status = std::make_shared<StatusArgs>();
  cmd = group->add_subcommand("status", "How far a run folder is, and what the rest will take");
  cmd->add_option("file", status->file, "experiment file")->required();
  cmd->add_option("--out", status->out, "run folder (default runs/experiments/<name>)");
  cmd->add_option("--workers", status->workers, "workers the rest's wall time is divided over")
      ->check(CLI::PositiveNumber);
  cmd->callback([status] { Status(*status); });

  auto slurm = std::make_shared<SlurmArgs>();
  cmd =
      group->add_subcommand("slurm", "Write an sbatch array job (one shard per task) and a merge");
  cmd->add_option("file", slurm->file, "experiment file")->required();
  cmd->add_option("--shards", slurm->shards, "array tasks")->check(CLI::PositiveNumber);
  cmd->add_option("--out", slurm->out, "run folder (default runs/experiments/<name>)");
  cmd->add_option("--cpus", slurm->cpus, "cpus (workers) per task");
  cmd->add_option("--time", slurm->time, "time limit per task");
  cmd->add_option("--partition", slurm->partition, "Slurm partition");
  cmd->add_option("--binary", slurm->binary, "g2dp binary the jobs run (default this one)");
  cmd->callback([slurm] { Slurm(*slurm); });
}

}  // namespace g2dp
