// Experiments: the file format and its errors, job lists and shards, rows files (round trip, gzip,
// a torn last line), and the runner: the same rows for 1 and 2 workers and for 2 shards merged, a
// resume that skips finished rows, a failing scenario that becomes a failed row, and a run killed
// with SIGKILL mid-way and restarted that loses no finished row and writes no torn row.
#include "experiments/sweep/experiment.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "experiments/cli/commands.h"
#include "experiments/report/diagnostics_rows.h"
#include "experiments/report/experiment_report.h"
#include "experiments/sweep/experiment_runner.h"
#include "experiments/sweep/run_provenance.h"
#include "experiments/sweep/run_seed.h"
#include "scenarios/scenario_io.h"
#include "tests/experiments/guided_test_util.h"

namespace g2dp {
namespace {

namespace fs = std::filesystem;

const char* const kExperiment = R"(name: tiny
suites: [SUITE]
modes: [nr, r]
baseline: IDM
variants:
  - {label: IDM, planner: idm}
  - {label: CV, planner: constant_velocity}
  - {label: IDM gentle, planner: idm, overrides: {idm.accel_max: 0.3}}
)";

class ExperimentTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("g2dp_experiment_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "suite");
    for (const char* id : {"road_a", "road_b", "road_c"}) {
      WriteScenario(guided_testing::StraightRoadScenario(id),
                    (dir_ / "suite" / (std::string(id) + ".json")).string());
    }
    std::string text = kExperiment;
    text.replace(text.find("SUITE"), 5, (dir_ / "suite").string());
    std::ofstream(dir_ / "tiny.yaml") << text;
  }
  void TearDown() override { fs::remove_all(dir_); }

  Experiment Tiny() const { return ReadExperiment((dir_ / "tiny.yaml").string()); }
  RunSummary Run(const std::string& out, int threads, Shard shard = {}) const {
    RunOptions options;
    options.out_dir = (dir_ / out).string();
    options.threads = threads;
    options.shard = shard;
    options.interactive = 0;
    return RunExperiment(Tiny(), options);
  }
  // The rows without their timing columns, sorted: what must not depend on workers or shards.
  static std::vector<std::string> Comparable(std::vector<ExperimentRow> rows) {
    std::vector<std::string> out;
    for (ExperimentRow& r : Deduplicated(std::move(rows))) {
      r.row.planner_ms = r.row.wall_s = 0.0;
      out.push_back(ExperimentCsvRow(r));
    }
    return out;
  }
  fs::path dir_;
};

TEST_F(ExperimentTest, FileErrorsNameTheField) {
  const auto error = [](const std::string& yaml) {
    try {
      ParseExperiment(ConfigNode::FromString(yaml, "e.yaml"));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string base = "name: x\nsuites: [val]\nvariants: [{label: A, planner: idm}]\n";
  EXPECT_NE(error(base + "modez: [nr]\n").find("did you mean 'modes'"), std::string::npos);
  EXPECT_NE(error(base + "modes: [nr, reactive]\n").find("reactive"), std::string::npos);
  EXPECT_NE(error(base + "baseline: B\n").find("'B'"), std::string::npos);
  EXPECT_NE(
      error(base + "dependency: [[A, A, A, B]]\n").find("'dependency.0': no variant labelled 'B'"),
      std::string::npos);
  EXPECT_NE(error(base + "dependency: [[A, A]]\n").find("[without_1, with_1, without_2, with_2]"),
            std::string::npos);
  EXPECT_NE(error(base + "dependency: A\n").find("list of comparisons"), std::string::npos);
  EXPECT_NE(
      error(base + "comparisons: [[A, C]]\n").find("'comparisons.0': no variant labelled 'C'"),
      std::string::npos);
  EXPECT_NE(error(base + "comparisons: [[A]]\n").find("must be [A, B] variant labels"),
            std::string::npos);
  EXPECT_EQ(ParseExperiment(ConfigNode::FromString(base + "comparisons: [[A, A]]\n", "e.yaml"))
                .comparisons.size(),
            1u);
  EXPECT_EQ(ParseExperiment(ConfigNode::FromString(base + "dependency: [[A, A, A, A]]\n", "e.yaml"))
                .dependency.size(),
            1u);
  EXPECT_NE(error("name: x\nsuites: [val]\nvariants: [{label: A, planner: idm}, {label: A, "
                  "planner: idm}]\n")
                .find("used twice"),
            std::string::npos);
  EXPECT_NE(error("name: x\nsuites: []\nvariants: [{planner: idm}]\n").find("suites"),
            std::string::npos);
  EXPECT_NE(error("name: x\nsuites: [val]\nvariants: [{planer: idm}]\n").find("planer"),
            std::string::npos);
  EXPECT_NE(error(base + "diagnostics: open_loop\n")
                .find("'diagnostics' must be true, false or closed_loop, got 'open_loop'"),
            std::string::npos);
  EXPECT_NE(error(base + "failure_counts: some\n").find("'failure_counts'"), std::string::npos);
  EXPECT_NE(error(base + "by_type: 2\n").find("'by_type'"), std::string::npos);
  EXPECT_NE(error(base + "overview: wide\n").find("'overview'"), std::string::npos);
  EXPECT_TRUE(
      ReportOptionsOf(ParseExperiment(ConfigNode::FromString(base + "overview: true\n"))).overview);
  EXPECT_NE(error(base + "latency: often\n").find("'latency'"), std::string::npos);
  EXPECT_TRUE(
      ReportOptionsOf(ParseExperiment(ConfigNode::FromString(base + "latency: true\n"))).latency);
  EXPECT_EQ(error(base), "");
  EXPECT_TRUE(
      ParseExperiment(ConfigNode::FromString(base + "failure_counts: true\n")).failure_counts);
  const Experiment e = ParseExperiment(ConfigNode::FromString(
      "name: x\nsuites: [val]\nvariants: [{planner: grid, refiner: pdm, overrides: "
      "{guidance.scale: 2.0, guidance.window: [6, 9]}}]\n"));
  EXPECT_EQ(e.variants[0].label, "grid + pdm");  // the default label
  EXPECT_EQ(e.baseline, "grid + pdm");
  ASSERT_EQ(e.variants[0].overrides.size(), 2u);
  EXPECT_EQ(e.variants[0].overrides[0], "guidance.scale=2.0");
  EXPECT_EQ(e.variants[0].overrides[1], "guidance.window=[6, 9]");
}

// diagnostics: closed_loop records the plan-to-plan change, the plans' largest acceleration and
// the at-fault collisions by type of every row, and nothing else.
TEST_F(ExperimentTest, ClosedLoopDiagnosticsRecordThePlanChangeOfEveryRow) {
  // road_hit: a stopped car 16 m ahead of the ego's start, in its lane.
  Scenario hit = guided_testing::StraightRoadScenario("road_hit");
  hit.agents[0].type = AgentType::kVehicle;
  for (AgentState& state : hit.agents[0].states) state.x = 30.0;
  WriteScenario(hit, (dir_ / "suite" / "road_hit.json").string());
  Experiment e = Tiny();
  e.diagnostics = Experiment::Diagnostics::kClosedLoop;
  RunOptions options;
  options.out_dir = (dir_ / "closed_loop").string();
  options.interactive = 0;
  const RunSummary s = RunExperiment(e, options);
  const auto rows = ReadExperimentRows(s.rows_path);
  const DiagnosticsByKey diagnostics = ReadDiagnosticsDir(options.out_dir);
  ASSERT_EQ(rows.size(), 24u);
  for (const ExperimentRow& row : rows) {
    const auto it = diagnostics.find(row.Key());
    ASSERT_NE(it, diagnostics.end()) << row.Key();
    const std::map<std::string, double>& d = it->second;
    EXPECT_EQ(d.size(), 8u);
    EXPECT_GE(d.at("plan_change_1s_p90_m"), d.at("plan_change_1s_m"));
    EXPECT_GE(d.at("plan_accel_max_p90_mps2"), d.at("plan_accel_max_mps2"));
    EXPECT_LT(d.at("plan_change_1s_m"), 0.5) << row.Key();  // IDM and CV keep their plan
    // In NR, constant velocity drives into the stopped car of road_hit (a stopped track, at
    // fault); IDM stops behind it.
    const double at_fault = d.at("at_fault_active_front") + d.at("at_fault_stopped_track") +
                            d.at("at_fault_active_lateral");
    EXPECT_EQ(at_fault, row.row.scores.at_fault_collisions) << row.Key();
    const bool hit_nr = row.row.scenario_id == "road_hit" && row.row.mode == "nr";
    if (row.variant == "CV" && hit_nr) {
      EXPECT_EQ(d.at("at_fault_stopped_track"), 1.0);
    }
    if (row.variant == "IDM") {
      EXPECT_EQ(at_fault, 0.0) << row.Key();
    }
    EXPECT_EQ(d.at("at_fault_vru"), 0.0) << row.Key();
  }
}

TEST_F(ExperimentTest, ShardsPartitionTheJobs) {
  const Experiment e = Tiny();
  const auto jobs = ExperimentJobs(e, [](const std::string& s) { return ListSuiteFiles(s); });
  ASSERT_EQ(jobs.size(), 3u * 2u * 3u);  // variants x modes x scenarios
  for (int n : {1, 2, 5}) {
    std::vector<int> holders(jobs.size(), 0);
    for (int k = 1; k <= n; ++k) {
      const Shard shard = Shard::Parse(std::to_string(k) + "/" + std::to_string(n));
      for (size_t i = 0; i < jobs.size(); ++i) holders[i] += shard.Holds(i);
    }
    for (int h : holders) EXPECT_EQ(h, 1) << n << " shards";
  }
  EXPECT_THROW(Shard::Parse("3/2"), std::invalid_argument);
  EXPECT_THROW(Shard::Parse("1-2"), std::invalid_argument);
  EXPECT_THROW(Shard::Parse("0/2"), std::invalid_argument);
}

TEST_F(ExperimentTest, RowsRoundTripPlainAndCompressedAndDropATornLine) {
  const RunSummary s = Run("run", 1);
  const auto rows = ReadExperimentRows(s.rows_path);
  ASSERT_EQ(rows.size(), 18u);
  const std::string gz = (dir_ / "rows.csv.gz").string();
  WriteExperimentRows(gz, rows);
  EXPECT_EQ(Comparable(ReadExperimentRows(gz)), Comparable(rows));
  // A torn last line is dropped by the reader and truncated by the repair.
  { std::ofstream(s.rows_path, std::ios::app) << "\"IDM\",\"x\",0,\"road_a\",\"following"; }
  bool torn = false;
  EXPECT_EQ(ReadExperimentRows(s.rows_path, &torn).size(), 18u);
  EXPECT_TRUE(torn);
  EXPECT_TRUE(RepairTornLastLine(s.rows_path));
  EXPECT_EQ(ReadExperimentRows(s.rows_path, &torn).size(), 18u);
  EXPECT_FALSE(torn);
  // A malformed complete line is an error naming the file and line.
  { std::ofstream(s.rows_path, std::ios::app) << "\"IDM\",\"x\",zero\n"; }
  try {
    ReadExperimentRows(s.rows_path);
    FAIL() << "a malformed row was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(s.rows_path + ":20"), std::string::npos) << e.what();
  }
}

// `g2dp experiment report --rows DIR` reads every rows file of a run folder, shards included, as
// their merge would: a sharded run can be read while it runs. A folder without rows is named.
TEST_F(ExperimentTest, ReportReadsARunFoldersShards) {
  Run("sharded", 1, Shard::Parse("1/2"));
  Run("sharded", 1, Shard::Parse("2/2"));
  ASSERT_FALSE(fs::exists(dir_ / "sharded" / "rows.csv"));
  WriteExperimentRows((dir_ / "merged.csv").string(), MergeShardRows((dir_ / "sharded").string()));
  const auto report = [&](const std::string& rows) {
    CLI::App app{"g2dp"};
    AddExperimentCommands(app);
    std::vector<std::string> args = {"experiment", "report", (dir_ / "tiny.yaml").string(),
                                     "--rows", rows};
    std::reverse(args.begin(), args.end());
    testing::internal::CaptureStdout();
    app.parse(args);
    return testing::internal::GetCapturedStdout();
  };
  const std::string from_folder = report((dir_ / "sharded").string());
  EXPECT_NE(from_folder.find("| CV | 3 | 0 |"), std::string::npos) << from_folder;
  EXPECT_EQ(from_folder, report((dir_ / "merged.csv").string()));
  fs::create_directories(dir_ / "empty");
  try {
    report((dir_ / "empty").string());
    ADD_FAILURE() << "a report of a folder without rows succeeded";
  } catch (const std::exception& e) {
    testing::internal::GetCapturedStdout();
    EXPECT_NE(std::string(e.what()).find((dir_ / "empty").string()), std::string::npos) << e.what();
  }
}

TEST_F(ExperimentTest, SameRowsForAnyWorkerCountAndShardSplit) {
  const auto one = Comparable(ReadExperimentRows(Run("one", 1).rows_path));
  const auto two = Comparable(ReadExperimentRows(Run("two", 2).rows_path));
  EXPECT_EQ(one, two);
  Run("sharded", 1, Shard::Parse("1/2"));
  Run("sharded", 2, Shard::Parse("2/2"));
  EXPECT_EQ(Comparable(MergeShardRows((dir_ / "sharded").string())), one);
  // The variants differ where they should: constant velocity hits the parked car, IDM stops.
  const std::string report = ExperimentReport(ReadExperimentRows(Run("one", 1).rows_path),
                                              {"IDM", "CV", "IDM gentle"}, "IDM");
  EXPECT_NE(report.find("| CV | 3 | 0 |"), std::string::npos) << report;
  EXPECT_NE(report.find("#### " + (dir_ / "suite").string() + " NR"), std::string::npos) << report;
}

// A variant's `simulator:` overrides apply to its runs only, after the experiment's section.
TEST_F(ExperimentTest, AVariantsSimulatorOverridesApplyToItsRunsOnly) {
  const std::string suite = (dir_ / "suite").string();
  const auto run = [&](const std::string& variant_simulator) {
    std::ofstream(dir_ / "sim.yaml")
        << "name: sim\nsuites: [" << suite << "]\nsimulator: {duration: 8.0}\nvariants:\n"
        << "  - {label: IDM, planner: idm}\n"
        << "  - {label: IDM 2 s, planner: idm, simulator: {" << variant_simulator << "}}\n";
    RunOptions options;
    options.out_dir = (dir_ / "sim").string();
    options.interactive = 0;
    fs::remove_all(options.out_dir);
    std::map<std::string, double> progress;
    for (const ExperimentRow& r : ReadExperimentRows(
             RunExperiment(ReadExperiment((dir_ / "sim.yaml").string()), options).rows_path)) {
      if (r.row.scenario_id == "road_a") progress[r.variant] = r.row.scores.ego_progress;
    }
    return progress;
  };
  const std::map<std::string, double> progress = run("duration: 2.0");
  ASSERT_EQ(progress.size(), 2u);
  EXPECT_GT(progress.at("IDM"), 0.0);
  // 2 s of driving (15.1 m) against 8 s (22.5 m: IDM stops behind the parked car)
  EXPECT_LT(progress.at("IDM 2 s") + 5.0, progress.at("IDM"));
  try {
    run("duraton: 2.0");
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("IDM 2 s"), std::string::npos) << what;
    EXPECT_NE(what.find("duraton"), std::string::npos) << what;
  }
}

TEST_F(ExperimentTest, ResumeSkipsFinishedRowsAndAFailingScenarioBecomesAFailedRow) {
  const RunSummary first = Run("resume", 2);
  EXPECT_EQ(first.ran, 18u);
  const RunSummary again = Run("resume", 2);
  EXPECT_EQ(again.skipped, 18u);
  EXPECT_EQ(again.ran, 0u);
  EXPECT_EQ(ReadExperimentRows(again.rows_path).size(), 18u);

  { std::ofstream(dir_ / "suite" / "road_d.json") << "{ not json"; }
  const RunSummary broken = Run("broken", 2);
  EXPECT_EQ(broken.ran, 24u);
  EXPECT_EQ(broken.failed, 6u);  // 3 variants x 2 modes on road_d
  int failed = 0;
  for (const ExperimentRow& r : ReadExperimentRows(broken.rows_path)) {
    if (r.row.status == "failed") {
      ++failed;
      EXPECT_NE(r.row.error.find("road_d"), std::string::npos) << r.row.error;
    }
  }
  EXPECT_EQ(failed, 6);
}

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// The provenance keeps one entry per invocation that ran jobs: a resume that runs nothing adds
// none, and the top level is the newest entry; the config is hashed.
TEST_F(ExperimentTest, ProvenanceKeepsTheRunsThatWroteTheRows) {
  Run("prov", 1);
  const nlohmann::json first = ReadJson(dir_ / "prov" / "provenance.json");
  ASSERT_EQ(first["runs"].size(), 1u);
  EXPECT_EQ(first["runs"][0]["jobs_run"], 18);
  EXPECT_EQ(first["git_revision"], first["runs"][0]["git_revision"]);
  EXPECT_EQ(first["config_hash"].get<std::string>().size(), 16u);
  EXPECT_NE(first["config"].get<std::string>().find("shard: 1/1"), std::string::npos);
  Run("prov", 1);
  const nlohmann::json again = ReadJson(dir_ / "prov" / "provenance.json");
  EXPECT_EQ(again["runs"].size(), 1u);
  EXPECT_EQ(again["config_hash"], first["config_hash"]);
}

// Old files without a history become its first entry; a variant's checkpoint override is hashed
// (a folder by its model.pt), and the hash is the file's bytes'; an unreadable file is named.
TEST_F(ExperimentTest, ProvenanceHashesCheckpointsAndReadsOldFiles) {
  fs::create_directories(dir_ / "ckpt");
  std::ofstream(dir_ / "ckpt" / "model.pt") << "weights";
  std::ofstream(dir_ / "other.pt") << "other weights";
  Experiment e = Tiny();
  e.variants[0].overrides.push_back("diffusion.checkpoint=" + (dir_ / "ckpt").string());
  e.variants[1].overrides.push_back("checkpoint=" + (dir_ / "other.pt").string());
  const nlohmann::json old = {
      {"git_revision", "0123abc"}, {"timestamp", "2026-01-01T00:00:00Z"}, {"config", "name: tiny"}};
  const nlohmann::json none_run = ExperimentProvenance(e, "name: tiny\n", 0, old);
  ASSERT_EQ(none_run["runs"].size(), 1u);
  EXPECT_EQ(none_run["git_revision"], "0123abc");
  EXPECT_FALSE(none_run["runs"][0].contains("config"));
  const nlohmann::json ran = ExperimentProvenance(e, "name: tiny\n", 5, old);
  ASSERT_EQ(ran["runs"].size(), 2u);
  EXPECT_EQ(ran["runs"][1]["jobs_run"], 5);
  EXPECT_NE(ran["git_revision"], "0123abc");
  const nlohmann::json& checkpoints = ran["checkpoints"];
  const std::string model = (dir_ / "ckpt" / "model.pt").string();
  ASSERT_TRUE(checkpoints.contains(model)) << checkpoints.dump();
  EXPECT_EQ(checkpoints[model], FileHash(model));
  ASSERT_TRUE(checkpoints.contains((dir_ / "other.pt").string()));
  EXPECT_NE(checkpoints[model], checkpoints[(dir_ / "other.pt").string()]);
  try {
    FileHash((dir_ / "missing.pt").string());
    FAIL() << "no throw";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("missing.pt"), std::string::npos);
  }
}

// A run folder seeded from committed rows (run_seed.h) runs only what they lack and what
// --rerun selects, and ends with the rows of a run from scratch; the seeded rows keep their
// diagnostics and the provenance its history.
TEST_F(ExperimentTest, SeededRunGoesOnFromCommittedRowsAndRerunsTheSelectedOnes) {
  const RunSummary full = Run("full", 2);
  std::vector<ExperimentRow> committed = ReadExperimentRows(full.rows_path);
  std::string diagnostics = DiagnosticsCsvHeader() + "\n";
  for (ExperimentRow& row : committed) {
    row.diagnostics["plan_change_1s_m"] = row.row.scores.score;
    for (const std::string& line : DiagnosticsCsvLines(row)) diagnostics += line + "\n";
  }
  const std::string source = (dir_ / "results" / "tiny.csv.gz").string();
  WriteExperimentRows(source, committed);
  WriteMaybeGzipped((dir_ / "results" / "tiny.diagnostics.csv.gz").string(), diagnostics);
  fs::copy_file(dir_ / "full" / "provenance.json", dir_ / "results" / "tiny.provenance.json");

  const std::string out = (dir_ / "seeded").string();
  const SeedSummary seeded = SeedRunFolder(out, source, {RowSelector::Parse("variant=CV,mode=r")});
  EXPECT_EQ(seeded.copied, 15u);
  EXPECT_EQ(seeded.left_to_rerun, 3u);
  EXPECT_TRUE(seeded.provenance_copied);
  const DiagnosticsByKey copied = ReadDiagnosticsDir(out);
  EXPECT_EQ(copied.size(), 15u);
  for (const ExperimentRow& row : committed) {
    EXPECT_EQ(copied.count(row.Key()), row.variant == "CV" && row.row.mode == "r" ? 0u : 1u);
  }

  const RunSummary resumed = Run("seeded", 2);
  EXPECT_EQ(resumed.skipped, 15u);
  EXPECT_EQ(resumed.ran, 3u);
  EXPECT_EQ(Comparable(ReadExperimentRows(resumed.rows_path)), Comparable(committed));
  EXPECT_EQ(ReadJson(dir_ / "seeded" / "provenance.json")["runs"].size(), 2u);

  // Seeding again copies nothing: the folder's rows win, nothing is appended twice.
  const SeedSummary again = SeedRunFolder(out, source, {});
  EXPECT_EQ(again.copied, 0u);
  EXPECT_EQ(again.already_there, 18u);
  EXPECT_EQ(ReadExperimentRows(resumed.rows_path).size(), 18u);

  // Rows of variants the experiment lacks (another experiment's rows) are not copied.
  const SeedSummary other =
      SeedRunFolder((dir_ / "other").string(), source, {},
                    [](const ExperimentRow& row) { return row.variant != "IDM gentle"; });
  EXPECT_EQ(other.copied, 12u);
  EXPECT_EQ(other.foreign, 6u);
  for (const ExperimentRow& row : ReadExperimentRows((dir_ / "other" / "rows.csv").string())) {
    EXPECT_NE(row.variant, "IDM gentle");
  }
}

// Shards started on a seeded folder (two processes, each with the same --resume-from) run only
// what rows.csv lacks, each its own part, and the merge equals a run from scratch.
TEST_F(ExperimentTest, ShardsOfASeededFolderRunOnlyWhatItLacks) {
  const RunSummary full = Run("full", 1);
  std::vector<ExperimentRow> committed = ReadExperimentRows(full.rows_path);
  committed.erase(std::remove_if(committed.begin(), committed.end(),
                                 [](const ExperimentRow& r) { return r.variant == "CV"; }),
                  committed.end());
  const std::string source = (dir_ / "results" / "tiny.csv.gz").string();
  WriteExperimentRows(source, committed);

  const std::string out = (dir_ / "sharded").string();
  std::vector<std::thread> seeders;
  std::vector<SeedSummary> seeds(2);
  for (int k = 0; k < 2; ++k) {
    seeders.emplace_back([&, k] { seeds[k] = SeedRunFolder(out, source, {}); });
  }
  for (std::thread& t : seeders) t.join();
  EXPECT_EQ(seeds[0].copied + seeds[1].copied, 12u);  // one copied, the other found them there
  EXPECT_EQ(seeds[0].already_there + seeds[1].already_there, 12u);

  const RunSummary first = Run("sharded", 1, Shard::Parse("1/2"));
  const RunSummary second = Run("sharded", 1, Shard::Parse("2/2"));
  EXPECT_EQ(first.ran + second.ran, 6u);  // CV's 3 scenarios x 2 modes
  EXPECT_EQ(first.skipped + second.skipped, 12u);
  EXPECT_EQ(Comparable(MergeShardRows(out)), Comparable(ReadExperimentRows(full.rows_path)));
  EXPECT_EQ(Run("sharded", 1, Shard::Parse("1/2")).ran, 0u);

  // The merged provenance keeps both shards' runs (the run of none adds no entry), oldest first.
  const nlohmann::json merged = MergedProvenance(out);
  ASSERT_EQ(merged["runs"].size(), 2u) << merged.dump(2);
  EXPECT_EQ(merged["runs"][0]["provenance_file"], "provenance.shard-1.json");
  EXPECT_EQ(merged["runs"][1]["provenance_file"], "provenance.shard-2.json");
  EXPECT_EQ(merged["runs"][0]["jobs_run"].get<int>() + merged["runs"][1]["jobs_run"].get<int>(), 6);
  EXPECT_EQ(merged["config_hash"],
            ReadJson(dir_ / "sharded" / "provenance.shard-2.json")["config_hash"]);
  EXPECT_EQ(merged["runs"][0]["config_hash"],
            ReadJson(dir_ / "sharded" / "provenance.shard-1.json")["config_hash"]);
  EXPECT_NE(merged["runs"][0]["config_hash"], merged["runs"][1]["config_hash"]);  // K/N differs
  EXPECT_FALSE(merged.contains("provenance_file"));
  EXPECT_TRUE(MergedProvenance((dir_ / "none").string()).is_null());
  // One file: its provenance as it is, untagged.
  EXPECT_EQ(MergedProvenance((dir_ / "full").string()),
            ReadJson(dir_ / "full" / "provenance.json"));
  EXPECT_EQ(ProvenanceBeside("a/b.csv.gz"), "a/b.provenance.json");
  // Seeding again copies nothing: the rows the shards wrote count as there too.
  const SeedSummary again = SeedRunFolder(out, full.rows_path, {});
  EXPECT_EQ(again.copied, 0u);
  EXPECT_EQ(again.already_there, 18u);
}

TEST(RowSelectorTest, MatchesEveryFieldGivenAndNamesBadInput) {
  ExperimentRow row{"IDM", "tafbw", 0, {}, {}};
  row.row.mode = "nr";
  row.row.scenario_id = "k729_000_ego1_0";
  EXPECT_TRUE(RowSelector::Parse("suite=tafbw").Matches(row));
  EXPECT_TRUE(RowSelector::Parse("suite=tafbw,mode=nr,seed=0").Matches(row));
  EXPECT_FALSE(RowSelector::Parse("suite=tafbw,mode=r").Matches(row));
  EXPECT_TRUE(RowSelector::Parse("scenario=k729_000_ego1_0,variant=IDM").Matches(row));
  for (const char* bad : {"colour=red", "suite", "=tafbw", "suite=", ""}) {
    try {
      RowSelector::Parse(bad);
      ADD_FAILURE() << "no throw for '" << bad << "'";
    } catch (const std::invalid_argument& error) {
      const std::string what = error.what();
      EXPECT_NE(what.find("--rerun"), std::string::npos) << what;
      if (std::string(bad) == "colour=red") {
        EXPECT_NE(what.find("'colour'"), std::string::npos) << what;
      }
    }
  }
  try {
    SeedRunFolder((fs::temp_directory_path() / "g2dp_seed_none").string(), "no/such/rows.csv.gz",
                  {});
    ADD_FAILURE() << "no throw";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("no/such/rows.csv.gz"), std::string::npos);
  }
}

TEST_F(ExperimentTest, KilledRunResumesWithoutLosingOrTearingRows) {
  const std::string binary = "./g2dp";  // the tests run in the build folder
  ASSERT_TRUE(fs::exists(binary)) << fs::current_path();
  // A diffusion planner (random weights) makes each job take a while, so the kill lands mid-run.
  guided_testing::UseSourceGuidanceConfigs();
  std::string text = kExperiment;
  text.replace(text.find("SUITE"), 5, (dir_ / "suite").string());
  text += "  - {label: Diffusion, planner: unguided, overrides: {diffusion.checkpoint: " +
          guided_testing::SharedCheckpoints().denoiser + "}}\n";
  std::ofstream(dir_ / "tiny.yaml") << text;
  const size_t total = 4 * 2 * 3;
  const std::string out = (dir_ / "killed").string();
  const std::string rows = out + "/rows.csv";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const std::string file = (dir_ / "tiny.yaml").string();
    execl(binary.c_str(), binary.c_str(), "experiment", "run", file.c_str(), "--threads", "1",
          "--out", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Kill it once some but not all rows are written.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  size_t seen = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    seen = fs::exists(rows) ? ReadExperimentRows(rows).size() : 0;
    if (seen >= 3) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_GE(seen, 3u) << "the run wrote too few rows before the deadline";
  bool torn = false;
  const size_t before_resume = ReadExperimentRows(rows, &torn).size();
  ASSERT_LT(before_resume, total) << "the run finished before the kill; nothing was tested";
  const RunSummary resumed = Run("killed", 2);
  EXPECT_EQ(resumed.skipped, before_resume);
  EXPECT_EQ(resumed.ran, total - before_resume);
  EXPECT_EQ(resumed.repaired, torn);
  EXPECT_EQ(Comparable(ReadExperimentRows(rows)),
            Comparable(ReadExperimentRows(Run("clean", 1).rows_path)));
}

}  // namespace
}  // namespace g2dp
