// Running an experiment's jobs (see experiment_runner.h).
#include "experiments/sweep/experiment_runner.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <numeric>
#include <set>
#include <stdexcept>
#include <thread>

#include "evaluation/plan_consistency.h"
#include "evaluation/simulator.h"
#include "experiments/assembly/guided_planner_factory.h"
#include "experiments/assembly/planner_registry.h"
#include "experiments/assembly/refined_planner.h"
#include "experiments/report/diagnostics_rows.h"
#include "experiments/sweep/experiment_status.h"
#include "experiments/sweep/progress.h"
#include "experiments/sweep/run_provenance.h"
#include "scenarios/scenario_io.h"

namespace g2dp {
namespace {

namespace fs = std::filesystem;

// Appends whole lines with one write(2) each, so a kill leaves at most one torn line.
class LineAppender {
 public:
  explicit LineAppender(const std::string& path)
      : fd_(::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT, 0644)) {
    if (fd_ < 0) throw std::runtime_error("cannot write " + path);
  }
  ~LineAppender() { ::close(fd_); }
  void Append(const std::string& line) {
    const std::string text = line + "\n";
    std::lock_guard<std::mutex> lock(mutex_);
    size_t written = 0;
    while (written < text.size()) {
      const ssize_t n = ::write(fd_, text.data() + written, text.size() - written);
      if (n < 0) throw std::runtime_error("write failed");
      written += static_cast<size_t>(n);
    }
  }

 private:
  int fd_;
  std::mutex mutex_;
};

ExperimentRow FailedRow(const ExperimentJob& job, const std::string& id, const std::string& type,
                        const std::string& error) {
  ExperimentRow row{job.variant, job.suite, job.seed, {}, {}};
  row.row.scenario_id = id;
  row.row.scenario_type = type;
  row.row.mode = job.mode;
  row.row.planner = job.variant;
  row.row.status = "failed";
  row.row.error = error;
  row.row.scores.score = 0.0;
  return row;
}

// The at-fault first contacts of the run by how nuPlan classifies them (evaluation/metrics.h 2.1):
// at_fault_active_front (the ego's front into a moving track), at_fault_stopped_track,
// at_fault_active_lateral, and at_fault_vru (those with a pedestrian or bicycle, any type).
void AddAtFaultCollisions(const CollisionResult& collisions, std::map<std::string, double>* out) {
  double front = 0, stopped = 0, lateral = 0, vru = 0;
  for (const Collision& c : collisions.collisions) {
    if (!c.at_fault) continue;
    front += c.type == CollisionType::kActiveFront;
    stopped += c.type == CollisionType::kStoppedTrack;
    lateral += c.type == CollisionType::kActiveLateral;
    vru += IsVulnerable(c.track_type);
  }
  (*out)["at_fault_active_front"] = front;
  (*out)["at_fault_stopped_track"] = stopped;
  (*out)["at_fault_active_lateral"] = lateral;
  (*out)["at_fault_vru"] = vru;
}

// The closed-loop diagnostics every variant gets with `diagnostics: true | closed_loop`: the
// plan-to-plan change 1 s ahead and each plan's largest implied acceleration
// (evaluation/plan_consistency.h), median and p90 over the scenario's calls, and the at-fault
// collisions by type (AddAtFaultCollisions).
void AddClosedLoopDiagnostics(const SimulationResult& result, std::map<std::string, double>* out) {
  AddAtFaultCollisions(result.collisions, out);
  const SimulationLog& log = result.log;
  const PlanAcceleration accel = MeasurePlanAcceleration(log);
  if (accel.calls > 0) {
    (*out)["plan_accel_max_mps2"] = accel.median_mps2;
    (*out)["plan_accel_max_p90_mps2"] = accel.p90_mps2;
  }
  const PlanChange change = MeasurePlanChange(log, 1.0);
  if (change.pairs == 0) return;
  (*out)["plan_change_1s_m"] = change.median_m;
  (*out)["plan_change_1s_p90_m"] = change.p90_m;
}

// With a refiner, the share of the calls whose output was the planner's own trajectory
// (refine_kept_sample), came from the planner's trajectories (refine_from_sample: pdm proposals
// on the sampled paths, the raw sample included) and was pdm's emergency brake
// (refine_emergency_brake); RefinedPlanner::ScenarioRefines.
void AddRefineDiagnostics(Planner& planner, std::map<std::string, double>* out) {
  const auto* refined = dynamic_cast<const RefinedPlanner*>(&planner);
  if (refined == nullptr || refined->scenario_refines().calls == 0) return;
  const RefinedPlanner::ScenarioRefines& r = refined->scenario_refines();
  (*out)["refine_kept_sample"] = static_cast<double>(r.kept_sample) / r.calls;
  (*out)["refine_from_sample"] = static_cast<double>(r.from_sample) / r.calls;
  (*out)["refine_emergency_brake"] = static_cast<double>(r.emergency_brake) / r.calls;
}

// True when `planner` names a guided planner file (the planners that record diagnostics).
bool IsGuidedPlanner(const std::string& planner) {
  return fs::exists(fs::path(GuidanceConfigDir()) / (planner + ".yaml"));
}

// The diagnostics `planner` recorded over its last scenario (a refined planner: its base's).
std::map<std::string, double> DiagnosticsOf(Planner& planner) {
  if (auto* refined = dynamic_cast<RefinedPlanner*>(&planner))
    return DiagnosticsOf(refined->base());
  if (auto* source = dynamic_cast<const DiagnosticsSource*>(&planner)) {
    return source->ScenarioDiagnostics();
  }
  return {};
}

std::unique_ptr<Planner> MakeJobPlanner(const Experiment& experiment, const ExperimentJob& job,
                                        const PlannerRegistry& registry) {
  const ExperimentVariant& variant = experiment.Variant(job.variant);
  ConfigNode planner = ConfigNode::FromString(
      "{}", experiment.source + ": variant '" + variant.label + "' overrides");
  std::vector<std::string> overrides = JobPlannerOverrides(variant, job.seed);
  if (experiment.diagnostics == Experiment::Diagnostics::kAll && IsGuidedPlanner(variant.planner)) {
    overrides.push_back("diagnostics.enabled=true");
  }
  planner.ApplyOverrides(overrides);
  ConfigNode refiner_overrides;
  refiner_overrides.ApplyOverrides(variant.refiner_overrides);
  return WrapWithRefiner(registry.Create(variant.planner, planner),
                         RefinerConfig(variant.refiner, refiner_overrides));
}

// Each variant's simulator: the experiment's `simulator:` overrides, then the variant's own.
std::map<std::string, Simulator> VariantSimulators(const Experiment& experiment) {
  std::map<std::string, Simulator> simulators;
  for (const ExperimentVariant& v : experiment.variants) {
    ConfigNode node =
        ConfigNode::FromString("{}", experiment.source + ": variant '" + v.label + "' simulator");
    node.ApplyOverrides(experiment.simulator_overrides);
    node.ApplyOverrides(v.simulator_overrides);
    simulators.emplace(v.label, Simulator(ReadOptions<SimulatorOptions>(node)));
  }
  return simulators;
}

// The row of one job; never throws (a failure becomes a failed row).
ExperimentRow RunJob(const Experiment& experiment, const ExperimentJob& job,
                     const PlannerRegistry& registry, const Simulator& simulator,
                     std::mutex* create_mutex) {
  const std::string stem = fs::path(job.scenario).filename().string();
  Scenario scenario;
  try {
    scenario = ReadScenario(job.scenario);
  } catch (const std::exception& e) {
    return FailedRow(job, stem, "", e.what());
  }
  const auto start = std::chrono::steady_clock::now();
  try {
    std::unique_ptr<Planner> planner;
    {  // yaml-cpp nodes are not safe to read from several threads at once
      std::lock_guard<std::mutex> lock(*create_mutex);
      planner = MakeJobPlanner(experiment, job, registry);
    }
    const SimulationResult result =
        simulator.RunAndEvaluate(scenario, *planner, StringToSimulationMode(job.mode));
    ExperimentRow row{job.variant, job.suite, job.seed, {}, {}};
    row.row.scenario_id = scenario.id;
    row.row.scenario_type = scenario.type;
    row.row.mode = job.mode;
    row.row.planner = job.variant;
    row.row.scores = result.scores;
    row.row.planner_ms = 1e3 * result.log.MeanPlannerSeconds();
    row.diagnostics = DiagnosticsOf(*planner);
    if (experiment.records_diagnostics()) {
      AddClosedLoopDiagnostics(result, &row.diagnostics);
      AddRefineDiagnostics(*planner, &row.diagnostics);
    }
    row.row.wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return row;
  } catch (const std::exception& e) {
    return FailedRow(job, scenario.id, scenario.type, e.what());
  }
}

// Rewrites the provenance file, keeping the history of the invocations that ran jobs
// (run_provenance.h).
void WriteProvenance(const Experiment& experiment, const RunOptions& options, size_t jobs_run,
                     const std::string& path) {
  YAML::Node resolved = YAML::LoadFile(experiment.source);
  resolved["shard"] = options.shard.ToString();
  nlohmann::json previous;
  if (fs::exists(path)) {
    std::ifstream in(path);
    previous = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (previous.is_discarded()) previous = nullptr;  // unreadable: start the history anew
  }
  const nlohmann::json provenance =
      ExperimentProvenance(experiment, YAML::Dump(resolved), jobs_run, previous);
  std::ofstream(path) << provenance.dump(2) << "\n";
}

}  // namespace

std::string JobKey(const ExperimentJob& job) {
  const std::string stem = fs::path(job.scenario).filename().string();
  ExperimentRow row{job.variant, job.suite, job.seed, {}, {}};
  row.row.mode = job.mode;
  row.row.scenario_id = stem.substr(0, stem.find('.'));
  return row.Key();
}

std::string RowsPath(const std::string& out_dir, const Shard& shard) {
  const std::string name = shard.count == 1 ? "rows.csv"
                                            : "rows.shard-" + std::to_string(shard.index) + "-of-" +
                                                  std::to_string(shard.count) + ".csv";
  return (fs::path(out_dir) / name).string();
}

RunSummary RunExperiment(const Experiment& experiment, const RunOptions& options) {
  RunSummary summary;
  fs::create_directories(options.out_dir);
  summary.rows_path = RowsPath(options.out_dir, options.shard);
  summary.repaired = RepairTornLastLine(summary.rows_path);
  std::set<std::string> done;  // in any rows file of the folder: shards skip rows.csv's seed
  std::vector<ExperimentRow> previous;  // their wall times weigh the ETA
  for (const fs::path& file : RunFolderFiles(options.out_dir, "rows", ".csv")) {
    for (ExperimentRow& row : ReadExperimentRows(file.string())) {
      done.insert(row.Key());
      previous.push_back(std::move(row));
    }
  }
  if (!fs::exists(summary.rows_path) || fs::file_size(summary.rows_path) == 0) {
    std::ofstream(summary.rows_path) << ExperimentCsvHeader() << "\n";
  }
  const std::vector<ExperimentJob> all = ExperimentJobs(
      experiment, [](const std::string& suite) { return ListSuiteFiles(ResolveSuitePath(suite)); });
  std::vector<ExperimentJob> jobs;
  for (size_t i = 0; i < all.size(); ++i) {
    if (!options.shard.Holds(i)) continue;
    ++summary.jobs;
    if (done.count(JobKey(all[i]))) {
      ++summary.skipped;
      continue;
    }
    jobs.push_back(all[i]);
  }
  WriteProvenance(experiment, options, jobs.size(),
                  (fs::path(options.out_dir) /
                   ("provenance" +
                    (options.shard.count == 1 ? std::string()
                                              : ".shard-" + std::to_string(options.shard.index)) +
                    ".json"))
                      .string());

  const std::map<std::string, Simulator> simulators = VariantSimulators(experiment);
  const PlannerRegistry registry = BuiltinPlannerRegistry();
  for (const ExperimentVariant& v : experiment.variants) {
    if (!registry.Contains(v.planner)) {
      throw ConfigError(experiment.source + ": variant '" + v.label +
                        "' names an unknown planner '" + v.planner + "'" +
                        DidYouMean(v.planner, registry.Names()));
    }
  }
  LineAppender rows(summary.rows_path);
  std::unique_ptr<LineAppender> diagnostics;
  if (experiment.records_diagnostics()) {
    const std::string path = DiagnosticsPath(options.out_dir, options.shard);
    RepairTornLastLine(path);
    if (!fs::exists(path) || fs::file_size(path) == 0) {
      std::ofstream(path) << DiagnosticsCsvHeader() << "\n";
    }
    diagnostics = std::make_unique<LineAppender>(path);
  }
  Progress progress("experiment " + experiment.name, jobs.size(), options.interactive);
  const std::vector<double> expected_s = ExpectedWallTimes(jobs, previous);
  progress.set_total_weight(std::accumulate(expected_s.begin(), expected_s.end(), 0.0));
  std::mutex create_mutex;
  std::atomic<size_t> next{0}, failed{0};
  const auto start = std::chrono::steady_clock::now();
  auto worker = [&]() {
    for (size_t i = next++; i < jobs.size(); i = next++) {
      const ExperimentRow row =
          RunJob(experiment, jobs[i], registry, simulators.at(jobs[i].variant), &create_mutex);
      if (row.row.status != "ok") ++failed;
      if (!done.count(row.Key())) {
        if (diagnostics) {  // before the row: a resumed run skips jobs by their row
          for (const std::string& line : DiagnosticsCsvLines(row)) diagnostics->Append(line);
        }
        rows.Append(ExperimentCsvRow(row));
      }
      progress.Done(expected_s[i]);
    }
  };
  const int threads = options.threads > 0
                          ? options.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int t = 0; t < std::min<int>(threads, std::max<size_t>(1, jobs.size())); ++t) {
    pool.emplace_back(worker);
  }
  for (std::thread& t : pool) t.join();
  progress.Finish();
  summary.ran = jobs.size();
  summary.failed = failed;
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

std::string DiagnosticsPath(const std::string& out_dir, const Shard& shard) {
  const std::string rows = fs::path(RowsPath(out_dir, shard)).filename().string();
  return (fs::path(out_dir) / ("diagnostics" + rows.substr(4))).string();
}

std::vector<ExperimentRow> MergeShardRows(const std::string& out_dir) {
  std::vector<ExperimentRow> all;
  const std::vector<fs::path> files = RunFolderFiles(out_dir, "rows", ".csv");
  if (files.empty()) throw std::runtime_error(out_dir + ": no rows.csv or rows.shard-*.csv");
  for (const fs::path& file : files) {
    std::vector<ExperimentRow> rows = ReadExperimentRows(file.string());
    all.insert(all.end(), rows.begin(), rows.end());
  }
  return Deduplicated(std::move(all));
}

}  // namespace g2dp
