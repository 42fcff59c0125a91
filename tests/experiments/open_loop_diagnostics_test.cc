// Open-loop diagnostics: footprint overlap and per-step shifts have known answers, a guided
// planner with diagnostics on returns the same plan as without them and records what it should,
// the diagnostics file round-trips (a torn last line is dropped, a bad line names file and line),
// and the report shows the paired change of an *_after row.
#include "experiments/assembly/open_loop_diagnostics.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "diffusion/dpm_solver.h"
#include "experiments/assembly/guided_planner_factory.h"
#include "experiments/report/diagnostics_report.h"
#include "experiments/report/diagnostics_rows.h"
#include "tests/experiments/guided_test_util.h"

namespace g2dp {
namespace {

using guided_testing::CheckpointOverrides;
using guided_testing::SharedInput;
using guided_testing::SharedScenario;

// A 1 m grid of 40 x 40 cells around the origin, with x >= `from_x` occupied.
std::vector<float> HalfPlaneSlice(const GridSpec& grid, double from_x) {
  std::vector<float> slice(grid.cells(), 0.0f);
  for (int j = 0; j < grid.size_y; ++j) {
    for (int i = 0; i < grid.size_x; ++i) {
      if (grid.CellCenterX(i) >= from_x) slice[j * grid.size_x + i] = 1.0f;
    }
  }
  return slice;
}

GridSpec MetreGrid() {
  GridSpec grid;
  grid.size_x = grid.size_y = 40;
  grid.resolution = 1.0;
  grid.origin_x = grid.origin_y = -20.0;
  return grid;
}

TEST(FootprintOverlapTest, CoveredShareOfTheBox) {
  const GridSpec grid = MetreGrid();
  VehicleParameters vehicle;
  vehicle.width = 2.0;
  vehicle.rear_length = 1.0;
  vehicle.front_length = 3.0;  // box x in [-1, 3] at the origin: 4 x 2 sample points
  const std::vector<float> slice = HalfPlaneSlice(grid, 1.5);  // cells x >= 1 occupied
  EXPECT_DOUBLE_EQ(FootprintOverlap(grid, slice.data(), vehicle, Pose2{0, 0, 0}), 0.5);
  EXPECT_DOUBLE_EQ(FootprintOverlap(grid, slice.data(), vehicle, Pose2{5, 0, 0}), 1.0);
  EXPECT_DOUBLE_EQ(FootprintOverlap(grid, slice.data(), vehicle, Pose2{-10, 0, 0}), 0.0);
  // Turned back on itself the box covers x in [-3, 1]: one point column of four is occupied.
  EXPECT_DOUBLE_EQ(FootprintOverlap(grid, slice.data(), vehicle, Pose2{0, 0, kPi}), 0.0);
  EXPECT_DOUBLE_EQ(FootprintOverlap(grid, slice.data(), vehicle, Pose2{1, 0, kPi}), 0.25);
  // Outside the grid reads 0, however occupied the edge is.
  EXPECT_DOUBLE_EQ(FootprintOverlap(grid, slice.data(), vehicle, Pose2{50, 0, 0}), 0.0);
}

TEST(TraceShiftsTest, MeanAndMaxOfGuidedCorrectionsInMetres) {
  SamplerTrace trace;
  SamplerTrace::Entry unguided;
  unguided.step.num_poses = 3;
  unguided.x0_raw = unguided.x0_corrected = std::vector<double>(12, 0.0);
  unguided.x0_corrected[4] = 1.0;  // ignored: not guided
  SamplerTrace::Entry a = unguided;
  a.guided = true;
  a.x0_corrected = a.x0_raw;
  a.x0_corrected[4] = 0.03;  // pose 1 moves 0.6 m along x, pose 2 0.8 m along y
  a.x0_corrected[9] = 0.04;
  SamplerTrace::Entry zero = unguided;
  zero.guided = true;
  zero.x0_corrected = zero.x0_raw;
  trace.entries = {unguided, a, zero};
  double mean = 0.0, max = 0.0;
  int guided = 0, zeros = 0;
  TraceShifts(trace, &mean, &max, &guided, &zeros);
  EXPECT_EQ(guided, 2);
  EXPECT_EQ(zeros, 1);
  EXPECT_NEAR(max, 0.8, 1e-12);
  EXPECT_NEAR(mean, (0.7 + 0.0) / 2, 1e-12);  // entry means 0.7 and 0
}

class DiagnosticsPlannerTest : public ::testing::Test {
 protected:
  void SetUp() override { guided_testing::UseSourceGuidanceConfigs(); }
};

// The grid planner with oracle occupancy, lambda 50 and `overrides`, reset on the shared scene.
std::unique_ptr<Planner> OracleGrid(const std::vector<std::string>& overrides) {
  ConfigNode config = CheckpointOverrides("grid");  // a fresh node: copies would share YAML
  config.ApplyOverrides({"occupancy=oracle", "guidance.scale=50"});
  config.ApplyOverrides(overrides);
  std::unique_ptr<Planner> planner = BuiltinPlannerRegistry().Create("grid", config);
  planner->Reset(SharedScenario());
  return planner;
}

// Plans `calls` times with both planners on the shared input; the positions must be identical.
void ExpectSamePlans(Planner& a, Planner& b, int calls) {
  const PlannerInput input = SharedInput();
  for (int call = 0; call < calls; ++call) {
    const Trajectory pa = a.Plan(input), pb = b.Plan(input);
    ASSERT_EQ(pa.size(), pb.size());
    for (int k = 0; k < pa.size(); ++k) {
      EXPECT_EQ(pa.poses[k].x, pb.poses[k].x) << "call " << call << " pose " << k;
      EXPECT_EQ(pa.poses[k].y, pb.poses[k].y) << "call " << call << " pose " << k;
    }
  }
}

// Diagnostics sample each call a second time with the hook off; the plan itself must not change.
TEST_F(DiagnosticsPlannerTest, SamePlanAndTheDiagnosticsOfEveryCall) {
  std::unique_ptr<Planner> a = OracleGrid({});
  std::unique_ptr<Planner> b =
      OracleGrid({"diagnostics.enabled=true", "diagnostics.predictor=constant_velocity"});
  ExpectSamePlans(*a, *b, 2);
  const auto& source = dynamic_cast<const DiagnosticsSource&>(*b);
  const std::map<std::string, double> d = source.ScenarioDiagnostics();
  EXPECT_EQ(d.at("calls"), 2.0);
  for (const char* name :
       {"energy_before", "energy_after", "step_shift_mean_m", "step_shift_max_m", "zero_gradient",
        "nonfinite_gradient", "oracle_overlap_1s_before", "oracle_overlap_3s_after",
        "predicted_overlap_2s_before", "predicted_overlap_2s_after"}) {
    EXPECT_TRUE(d.count(name)) << name;
  }
  EXPECT_GT(d.at("step_shift_max_m"), 0.0);  // lambda 50 moves the plan
  EXPECT_GE(d.at("step_shift_max_m"), d.at("step_shift_mean_m"));
  EXPECT_EQ(d.at("nonfinite_gradient"), 0.0);
  EXPECT_TRUE(dynamic_cast<const DiagnosticsSource&>(*a).ScenarioDiagnostics().empty());
  b->Reset(SharedScenario());
  EXPECT_TRUE(source.ScenarioDiagnostics().empty());
}

// With a warm start the probe call (hook off) must not move the plan the next call starts from.
TEST_F(DiagnosticsPlannerTest, TheProbeCallKeepsTheWarmStart) {
  std::unique_ptr<Planner> a = OracleGrid({"diffusion.warm_start.t=0.5"});
  std::unique_ptr<Planner> b = OracleGrid({"diffusion.warm_start.t=0.5", "diagnostics.enabled=true",
                                           "diagnostics.predictor=constant_velocity"});
  ExpectSamePlans(*a, *b, 3);
}

TEST_F(DiagnosticsPlannerTest, BadOptionsNameTheField) {
  ConfigNode bad = CheckpointOverrides("grid");
  bad.ApplyOverrides({"diagnostics.enabled=true", "diagnostics.overlap_times=[1.0, -2.0]"});
  try {
    BuiltinPlannerRegistry().Create("grid", bad);
    FAIL() << "negative overlap time accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("overlap_times"), std::string::npos) << e.what();
  }
}

ExperimentRow Row(const std::string& variant, const std::string& scenario,
                  std::map<std::string, double> diagnostics) {
  ExperimentRow row;
  row.variant = variant;
  row.suite = "tune";
  row.row.mode = "nr";
  row.row.scenario_id = scenario;
  row.diagnostics = std::move(diagnostics);
  return row;
}

TEST(DiagnosticsRowsTest, RoundTripTornLineAndBadLine) {
  const std::string path = guided_testing::TempDir("diagnostics_rows") + "/diagnostics.csv";
  const ExperimentRow row = Row("Grid, oracle", "s1", {{"calls", 150}, {"x_after", 0.0125}});
  {
    std::ofstream out(path);
    out << DiagnosticsCsvHeader() << "\n";
    for (const std::string& line : DiagnosticsCsvLines(row)) out << line << "\n";
    out << "\"Grid, oracle\",\"tune\",\"nr\",0,\"s2\",\"calls\",1";  // torn: no newline
  }
  const DiagnosticsByKey read = ReadDiagnostics(path);
  ASSERT_EQ(read.size(), 1u);
  EXPECT_EQ(read.at(row.Key()).at("calls"), 150.0);
  EXPECT_EQ(read.at(row.Key()).at("x_after"), 0.0125);
  std::ofstream(path, std::ios::app) << "\n\"v\",\"tune\",\"nr\",0,\"s3\",\"calls\",oops\n";
  try {
    ReadDiagnostics(path);
    FAIL() << "bad value accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":5"), std::string::npos) << e.what();
  }
}

TEST(DiagnosticsRowsTest, ShardFilesMergeIntoOneCompressedFile) {
  const std::string dir = guided_testing::TempDir("diagnostics_merge");
  const ExperimentRow a = Row("Grid", "s1", {{"calls", 10}});
  const ExperimentRow b = Row("Grid", "s2", {{"calls", 20}, {"y", 0.5}});
  for (const auto& [file, row] : {std::pair{"diagnostics.shard-1-of-2.csv", a},
                                  std::pair{"diagnostics.shard-2-of-2.csv", b}}) {
    std::ofstream out(dir + "/" + file);
    out << DiagnosticsCsvHeader() << "\n";
    for (const std::string& line : DiagnosticsCsvLines(row)) out << line << "\n";
  }
  const std::string merged = dir + "/merged.diagnostics.csv.gz";
  EXPECT_EQ(MergeDiagnosticsFiles(dir, merged), 3u);
  const DiagnosticsByKey read = ReadDiagnostics(merged);
  EXPECT_EQ(read.at(a.Key()).at("calls"), 10.0);
  EXPECT_EQ(read.at(b.Key()).at("y"), 0.5);
  EXPECT_EQ(MergeDiagnosticsFiles(guided_testing::TempDir("diagnostics_none"), merged + "2"), 0u);
  EXPECT_FALSE(std::filesystem::exists(merged + "2"));
}

TEST(DiagnosticsRowsTest, TheDiagnosticsFileSitsBesideTheRowsFile) {
  EXPECT_EQ(DiagnosticsBeside("experiments/results/a.csv.gz"),
            "experiments/results/a.diagnostics.csv.gz");
  EXPECT_EQ(DiagnosticsBeside("runs/x/merged.csv"), "runs/x/merged.diagnostics.csv");
  EXPECT_EQ(DiagnosticsBeside("rows"), "rows.diagnostics.csv.gz");
}

TEST(DiagnosticsReportTest, AfterRowsShowThePairedChange) {
  std::vector<ExperimentRow> rows;
  DiagnosticsByKey diagnostics;
  for (int s = 0; s < 20; ++s) {
    const std::string id = "s" + std::to_string(s);
    rows.push_back(Row("Grid", id, {}));
    diagnostics[rows.back().Key()] = {{"x_before", 0.1 + 0.01 * s}, {"x_after", 0.05 + 0.01 * s}};
    rows.push_back(Row("None", id, {}));
  }
  const std::string table = DiagnosticsReport(rows, diagnostics, {"None", "Grid"});
  EXPECT_NE(table.find("| diagnostic | None | Grid |"), std::string::npos) << table;
  EXPECT_NE(table.find("| x_after | - | 0.1450 (-0.0500 [-0.0500, -0.0500] *) |"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("| x_before | - | 0.1950 |"), std::string::npos) << table;
  EXPECT_TRUE(DiagnosticsReport(rows, {}, {"None", "Grid"}).empty());
}

// With a baseline, a diagnostic both variants have shows the paired change from the baseline over
// their common scenarios; the baseline's own column, *_before rows and the call count show the
// mean alone.
TEST(DiagnosticsReportTest, OtherRowsShowThePairedChangeFromTheBaseline) {
  std::vector<ExperimentRow> rows;
  DiagnosticsByKey diagnostics;
  for (int s = 0; s < 20; ++s) {
    const std::string id = "s" + std::to_string(s);
    rows.push_back(Row("None", id, {}));
    diagnostics[rows.back().Key()] = {{"plan_change_1s_m", 1.0 + 0.1 * s}, {"calls", 150.0}};
    if (s == 19) continue;  // the baseline's last scenario has no Warm row
    rows.push_back(Row("Warm", id, {}));
    diagnostics[rows.back().Key()] = {
        {"plan_change_1s_m", 0.2 + 0.1 * s}, {"x_before", 1.0}, {"calls", 150.0}};
  }
  const std::string table = DiagnosticsReport(rows, diagnostics, {"None", "Warm"}, {}, "None");
  EXPECT_NE(table.find("paired change from None"), std::string::npos) << table;
  EXPECT_NE(table.find("| plan_change_1s_m | 1.9500 | 1.1000 (-0.8000 [-0.8000, -0.8000] *) |"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("| x_before | - | 1.0000 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| calls | 150.0000 | 150.0000 |"), std::string::npos) << table;
}

// The tables follow the experiment's suites and modes (ReportOptions), as the report's sections.
TEST(DiagnosticsReportTest, TablesFollowTheExperimentsSuitesAndModes) {
  std::vector<ExperimentRow> rows;
  DiagnosticsByKey diagnostics;
  for (const char* suite : {"ngsim", "tafbw"}) {
    for (const char* mode : {"nr", "r"}) {
      rows.push_back(Row("Grid", "s0", {}));
      rows.back().suite = suite;
      rows.back().row.mode = mode;
      diagnostics[rows.back().Key()] = {{"calls", 150.0}};
    }
  }
  ReportOptions options;
  options.suites = {"tafbw", "ngsim"};
  options.modes = {"r", "nr"};
  const std::string table = DiagnosticsReport(rows, diagnostics, {"Grid"}, options);
  const size_t first = table.find("#### tafbw R"), second = table.find("#### tafbw NR"),
               third = table.find("#### ngsim R"), fourth = table.find("#### ngsim NR");
  ASSERT_NE(fourth, std::string::npos) << table;
  EXPECT_LT(first, second) << table;
  EXPECT_LT(second, third) << table;
  EXPECT_LT(third, fourth) << table;
}

}  // namespace
}  // namespace g2dp
