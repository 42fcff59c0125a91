// RefinedPlanner, the refiner config resolution, refine energies from config, and
// `g2dp simulate --refiner`.
#include "experiments/assembly/refined_planner.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "evaluation/baseline_planners.h"
#include "experiments/assembly/guided_planner_factory.h"
#include "experiments/assembly/planner_registry.h"
#include "experiments/cli/commands.h"
#include "experiments/report/result_table.h"
#include "scenarios/scenario_io.h"
#include "tests/experiments/guided_test_util.h"

namespace g2dp {
namespace {

namespace fs = std::filesystem;

// The planner input at the scenario's start frame (current states only).
struct Fixture {
  Scenario scenario = guided_testing::StraightRoadScenario("refine_fixture");
  VehicleParameters vehicle;
  PlannerInput input;

  Fixture() {
    const int frame = scenario.start_frame();
    input.frame = frame;
    input.time = scenario.TimeOf(frame);
    input.ego = scenario.ego_initial;
    input.ego_history = {input.ego};
    for (const Agent& agent : scenario.agents) {
      ObservedAgent observed;
      observed.id = agent.id;
      observed.type = agent.type;
      observed.length = agent.length;
      observed.width = agent.width;
      observed.history = {agent.states[frame]};
      input.agents.push_back(observed);
    }
    input.map = &scenario.map;
    input.route = &scenario.route;
    input.vehicle = &vehicle;
  }
};

std::string SourceConfigDir() { return std::string(G2DP_SOURCE_DIR) + "/experiments/configs"; }

ConfigNode PdmNode() {
  ::setenv("G2DP_REFINE_CONFIG_DIR", SourceConfigDir().c_str(), 1);
  return RefinerConfig("pdm", ConfigNode());
}

// Records what it was asked, then behaves as `mode` says.
class ScriptedRefiner : public Refiner {
 public:
  enum class Mode { kShift, kFail, kThrow, kEmpty };
  explicit ScriptedRefiner(Mode mode) : mode_(mode) {}
  std::string_view name() const override { return "scripted"; }
  RefineResult Refine(const RefineRequest& request) override {
    energies = request.energy ? static_cast<int>(request.energy->terms().size()) : 0;
    previous = request.previous ? std::optional<Trajectory>(*request.previous) : std::nullopt;
    candidates = request.candidates ? static_cast<int>(request.candidates->size()) : -1;
    if (request.energy) {
      energy_ok = request.energy->Evaluate(request.sample->InFrame(request.input->ego.pose),
                                           &energy_value, nullptr);
    }
    switch (mode_) {
      case Mode::kFail:
        return ReturnInput(request, name(), RefineStatus::kFailed, "scripted failure");
      case Mode::kThrow:
        throw std::runtime_error("scripted exception");
      case Mode::kEmpty:
        return RefineResult{};
      case Mode::kShift:
        break;
    }
    RefineResult result;
    result.trajectory = *request.sample;
    for (size_t k = 1; k < result.trajectory.poses.size(); ++k) result.trajectory.poses[k].y += 0.5;
    result.summary.refiner = "scripted";
    result.summary.status = RefineStatus::kSuccess;
    return result;
  }
  int energies = -2, candidates = -2;
  std::optional<Trajectory> previous;  // the request's previous result, if any
  bool energy_ok = false;
  double energy_value = -1.0;

 private:
  Mode mode_;
};

// A planner that also exposes three candidates (as a diffusion planner's S samples).
class ThreeCandidatePlanner : public Planner, public CandidateSource {
 public:
  std::string_view name() const override { return "three"; }
  Trajectory Plan(const PlannerInput& input, PlannerReport*) override {
    ConstantVelocityPlanner base;
    Trajectory plan = base.Plan(input, nullptr);
    candidates_.assign(3, plan);
    return plan;
  }
  std::vector<Trajectory> LastCandidates(const PlannerInput&) const override { return candidates_; }

 private:
  std::vector<Trajectory> candidates_;
};

TEST(RefinedPlannerTest, PdmAfterConstantVelocityStartsAtTheEgoAndReports) {
  Fixture f;
  auto planner = WrapWithRefiner(std::make_unique<ConstantVelocityPlanner>(), PdmNode());
  EXPECT_EQ(planner->name(), "constant_velocity+pdm");
  PlannerReport report;
  const Trajectory plan = planner->Plan(f.input, &report);
  ASSERT_GE(plan.size(), 2);
  EXPECT_NEAR(plan.poses[0].x, f.input.ego.pose.x, 1e-6);
  EXPECT_NEAR(plan.poses[0].y, f.input.ego.pose.y, 1e-6);
  EXPECT_NEAR(plan.poses[0].heading, f.input.ego.pose.heading, 1e-6);
  EXPECT_NE(report.summary.find("refine: pdm:"), std::string::npos) << report.summary;
  const auto& refined = dynamic_cast<RefinedPlanner&>(*planner);
  EXPECT_EQ(refined.last_summary().refiner, "pdm");
  EXPECT_TRUE(refined.last_summary().ok()) << refined.last_summary().BriefReport();
  EXPECT_GT(refined.last_summary().num_candidates, 1);  // pdm's proposals
  EXPECT_FALSE(refined.last_summary().winner_name.empty());
}

TEST(RefinedPlannerTest, AFailingRefinerFallsBackToThePlannersTrajectory) {
  Fixture f;
  const Trajectory base = ConstantVelocityPlanner().Plan(f.input, nullptr);
  for (auto mode : {ScriptedRefiner::Mode::kFail, ScriptedRefiner::Mode::kThrow,
                    ScriptedRefiner::Mode::kEmpty}) {
    RefinedPlanner planner(std::make_unique<ConstantVelocityPlanner>(),
                           std::make_unique<ScriptedRefiner>(mode));
    PlannerReport report;
    const Trajectory plan = planner.Plan(f.input, &report);
    ASSERT_EQ(plan.size(), base.size());
    for (int k = 0; k < plan.size(); ++k) {
      EXPECT_DOUBLE_EQ(plan.poses[k].x, base.poses[k].x);
      EXPECT_DOUBLE_EQ(plan.poses[k].y, base.poses[k].y);
    }
    const RefineSummary& summary = planner.last_summary();
    EXPECT_EQ(summary.status, RefineStatus::kFailed) << summary.BriefReport();
    EXPECT_TRUE(summary.returned_input);
    EXPECT_FALSE(summary.fallback_reason.empty());
    EXPECT_NE(report.summary.find("input returned"), std::string::npos) << report.summary;
  }
}

// The counts of what the refiner returned: a fallback keeps the planner's trajectory; a pdm
// winner is named by its proposal, counted from the sample when it is the sample or on its path;
// Reset starts the count again.
TEST(RefinedPlannerTest, CountsWhatTheRefinerReturnedOverAScenario) {
  Fixture f;
  RefinedPlanner failing(std::make_unique<ConstantVelocityPlanner>(),
                         std::make_unique<ScriptedRefiner>(ScriptedRefiner::Mode::kFail));
  RefinedPlanner shifting(std::make_unique<ConstantVelocityPlanner>(),
                          std::make_unique<ScriptedRefiner>(ScriptedRefiner::Mode::kShift));
  for (int call = 0; call < 3; ++call) {
    failing.Plan(f.input, nullptr);
    shifting.Plan(f.input, nullptr);
  }
  EXPECT_EQ(failing.scenario_refines().calls, 3);
  EXPECT_EQ(failing.scenario_refines().kept_sample, 3);
  EXPECT_EQ(shifting.scenario_refines().calls, 3);
  EXPECT_EQ(shifting.scenario_refines().kept_sample, 0);
  EXPECT_EQ(shifting.scenario_refines().from_sample, 0);

  auto pdm = WrapWithRefiner(std::make_unique<ConstantVelocityPlanner>(), PdmNode());
  auto& refined = dynamic_cast<RefinedPlanner&>(*pdm);
  pdm->Plan(f.input, nullptr);
  const std::string winner = refined.last_summary().winner_name;
  const RefinedPlanner::ScenarioRefines& r = refined.scenario_refines();
  EXPECT_EQ(r.calls, 1);
  EXPECT_EQ(r.kept_sample, refined.last_summary().returned_input ? 1 : 0) << winner;
  EXPECT_EQ(r.from_sample, winner.rfind("sample", 0) == 0 ? 1 : 0) << winner;
  EXPECT_LE(r.kept_sample, r.from_sample) << winner;  // a kept sample is the raw "sample"
  pdm->Reset(Scenario{});
  EXPECT_EQ(refined.scenario_refines().calls, 0);
}

TEST(RefinedPlannerTest, PassesCandidatesAndConfiguredEnergies) {
  Fixture f;
  const ConfigNode energy = ConfigNode::FromString(
      "terms:\n  - {name: drivable_area, weight: 2.0}\n  - {name: route, weight: 1.0}");
  auto refiner = std::make_unique<ScriptedRefiner>(ScriptedRefiner::Mode::kShift);
  ScriptedRefiner* seen = refiner.get();
  RefinedPlanner planner(std::make_unique<ThreeCandidatePlanner>(), std::move(refiner),
                         ReadRefineEnergies(energy, nullptr));
  const Trajectory plan = planner.Plan(f.input, nullptr);
  EXPECT_EQ(seen->candidates, 3);
  EXPECT_EQ(seen->energies, 2);  // one weighted sum of the two terms
  EXPECT_TRUE(seen->energy_ok);
  EXPECT_GE(seen->energy_value, 0.0);
  ASSERT_GE(plan.size(), 2);
  EXPECT_NEAR(plan.poses[1].y, f.input.ego.pose.y + 0.5, 1e-9);  // the refined one came back

  // A plain planner exposes no candidates; no energy node builds no energies.
  auto plain = std::make_unique<ScriptedRefiner>(ScriptedRefiner::Mode::kShift);
  seen = plain.get();
  RefinedPlanner unrefined(std::make_unique<ConstantVelocityPlanner>(), std::move(plain),
                           ReadRefineEnergies(ConfigNode(), nullptr));
  unrefined.Plan(f.input, nullptr);
  EXPECT_EQ(seen->candidates, -1);
  EXPECT_EQ(seen->energies, 0);
}

TEST(RefinedPlannerTest, HandsTheRefinerItsPreviousResultUntilReset) {
  Fixture f;
  auto refiner = std::make_unique<ScriptedRefiner>(ScriptedRefiner::Mode::kShift);
  ScriptedRefiner* seen = refiner.get();
  RefinedPlanner planner(std::make_unique<ConstantVelocityPlanner>(), std::move(refiner));
  const Trajectory first = planner.Plan(f.input, nullptr);
  EXPECT_FALSE(seen->previous.has_value());  // a scenario's first step has none
  planner.Plan(f.input, nullptr);
  ASSERT_TRUE(seen->previous.has_value());
  ASSERT_EQ(seen->previous->size(), first.size());
  EXPECT_DOUBLE_EQ(seen->previous->poses[5].y, first.poses[5].y);  // the refined one
  planner.Reset(f.scenario);
  planner.Plan(f.input, nullptr);
  EXPECT_FALSE(seen->previous.has_value());
}

TEST(RefinedPlannerTest, GuidedPlannersHandTheirSamplesToTheRefiner) {
  // --planner unguided|grid|sparse_* --refiner X: the guided planner's S samples reach the refiner.
  guided_testing::UseSourceGuidanceConfigs();
  ConfigNode overrides = guided_testing::CheckpointOverrides("unguided");
  overrides.ApplyOverride("diffusion.num_samples=3");
  auto refiner = std::make_unique<ScriptedRefiner>(ScriptedRefiner::Mode::kShift);
  ScriptedRefiner* seen = refiner.get();
  RefinedPlanner planner(BuiltinPlannerRegistry().Create("unguided", overrides),
                         std::move(refiner));
  planner.Reset(guided_testing::SharedScenario());
  const Trajectory plan = planner.Plan(guided_testing::SharedInput(), nullptr);
  ASSERT_GE(plan.size(), 2);
  EXPECT_EQ(seen->candidates, 3);
}

TEST(RefineEnergiesTest, BadTermsAndMissingCostVolumeAreConfigErrors) {
  EXPECT_THROW(ReadRefineEnergies(ConfigNode::FromString("terms: [{name: gird}]"), nullptr),
               ConfigError);
  try {
    ReadRefineEnergies(ConfigNode::FromString("terms: [{name: grid}]"), nullptr);
    FAIL() << "grid without occupancy accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("occupancy"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadRefineEnergies(ConfigNode::FromString("termz: []"), nullptr), ConfigError);
}

TEST(RefineEnergiesTest, GridTermBuildsItsCostVolumeWithThePredictor) {
  Fixture f;
  const ConfigNode node = ConfigNode::FromString(
      "occupancy: constant_velocity\n"
      "occupancy_options: {grid: {grid: {size_x: 140, size_y: 40, origin_x: -10, origin_y: -10}}}\n"
      "cost_volume: {gamma: 1.0}\n"
      "terms: [{name: grid, weight: 1.0}]");
  const RefineEnergies energies = ReadRefineEnergies(node, nullptr);
  ASSERT_NE(energies.context, nullptr);
  const EnergyContext& context = energies.context->For(f.input);
  ASSERT_NE(context.cost_volume, nullptr);
  std::unique_ptr<WeightedSum> energy = BuildWeightedSum(context, energies.terms);
  ASSERT_NE(energy, nullptr);
  // Driving into the parked car (46 m ahead of the ego) and staying there costs more than standing
  // still on free road (psi = O here: gamma 1).
  Trajectory still, ahead;
  still.dt = ahead.dt = 0.1;
  for (int k = 0; k <= 30; ++k) {
    still.poses.push_back(Pose2{0, 0, 0});
    ahead.poses.push_back(Pose2{std::min(46.0, 2.0 * k), 0, 0});
  }
  double e_still = 0.0, e_ahead = 0.0;
  ASSERT_TRUE(energy->Evaluate(still, &e_still, nullptr));
  ASSERT_TRUE(energy->Evaluate(ahead, &e_ahead, nullptr));
  EXPECT_GT(e_ahead, e_still);
}

TEST(RefinerConfigTest, ShippedFileMergedWithOverrides) {
  ::setenv("G2DP_REFINE_CONFIG_DIR", SourceConfigDir().c_str(), 1);
  ConfigNode overrides;
  overrides.ApplyOverride("pdm.horizon_steps=20");
  const ConfigNode node = RefinerConfig("pdm", overrides);
  EXPECT_EQ(node.yaml()["type"].as<std::string>(), "pdm");
  EXPECT_EQ(node.yaml()["pdm"]["horizon_steps"].as<int>(), 20);
  EXPECT_EQ(node.yaml()["pdm"]["speed_fractions"].size(), 5u);  // kept from the file
  // refiner.type=ipopt alone selects the ipopt file.
  ConfigNode by_type;
  by_type.ApplyOverride("type=ipopt");
  EXPECT_TRUE(RefinerConfig("", by_type).Has("ipopt"));
  // Conflicting names, and none without a file.
  EXPECT_THROW(RefinerConfig("pdm", by_type), ConfigError);
  EXPECT_EQ(RefinerConfig("", ConfigNode()).yaml()["type"].as<std::string>(), "none");
  auto planner = WrapWithRefiner(std::make_unique<ConstantVelocityPlanner>(),
                                 RefinerConfig("none", ConfigNode()));
  EXPECT_EQ(planner->name(), "constant_velocity");
  EXPECT_THROW(WrapWithRefiner(std::make_unique<ConstantVelocityPlanner>(),
                               RefinerConfig("pmd", ConfigNode())),
               std::invalid_argument);
}

class SimulateRefinerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ::setenv("G2DP_REFINE_CONFIG_DIR", SourceConfigDir().c_str(), 1);
    dir_ = fs::temp_directory_path() / ("g2dp_refined_sim_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "suite");
    WriteScenario(guided_testing::StraightRoadScenario("straight_a"),
                  (dir_ / "suite/a.json").string());
    WriteScenario(guided_testing::StraightRoadScenario("straight_b"),
                  (dir_ / "suite/b.json").string());
  }
  void TearDown() override { fs::remove_all(dir_); }
  void Simulate(std::vector<std::string> args) {
    CLI::App app{"g2dp"};
    AddSimulateCommand(app);
    std::reverse(args.begin(), args.end());
    app.parse(args);
  }
  fs::path dir_;
};

TEST_F(SimulateRefinerTest, RefinerNamesTheRowsAndProvenance) {
  const std::string out = (dir_ / "out").string();
  Simulate({"simulate", "--suite", (dir_ / "suite").string(), "--planner", "constant_velocity",
            "--refiner", "pdm", "--mode", "nr", "--threads", "1", "--limit", "2", "--out", out,
            "refiner.pdm.speed_fractions=[0.5,1.0]", "simulator.duration=2.0"});
  const std::vector<ResultRow> rows = ReadResultCsv(out + "/results.csv");
  ASSERT_EQ(rows.size(), 2u);
  for (const ResultRow& row : rows) {
    EXPECT_EQ(row.planner, "constant_velocity+pdm");
    EXPECT_EQ(row.status, "ok") << row.error;
    EXPECT_EQ(row.mode, "nr");
  }
  std::ifstream prov(out + "/provenance.json");
  std::stringstream text;
  text << prov.rdbuf();
  EXPECT_NE(text.str().find("constant_velocity+pdm"), std::string::npos);
  EXPECT_NE(text.str().find("speed_fractions"), std::string::npos);  // the refiner config
  EXPECT_NE(text.str().find("refine_pdm.yaml"), std::string::npos);  // and its source
  EXPECT_NE(text.str().find("--refiner pdm"), std::string::npos);    // the command line
  EXPECT_NE(text.str().find("refiner.pdm.speed_fractions=[0.5,1.0]"), std::string::npos);
  std::ifstream summary(out + "/summary.md");
  std::stringstream table;
  table << summary.rdbuf();
  EXPECT_NE(table.str().find("constant_velocity+pdm"), std::string::npos) << table.str();
}

TEST_F(SimulateRefinerTest, AResumeRepairsATornRowAndLosesNoFinishedOne) {
  const std::string out = (dir_ / "torn").string();
  const std::vector<std::string> args = {"simulate",
                                         "--suite",
                                         (dir_ / "suite").string(),
                                         "--planner",
                                         "constant_velocity",
                                         "--mode",
                                         "nr",
                                         "--threads",
                                         "1",
                                         "--out",
                                         out,
                                         "simulator.duration=2.0"};
  Simulate(args);
  const std::string csv = out + "/results.csv";
  const std::vector<ResultRow> complete = ReadResultCsv(csv);
  ASSERT_EQ(complete.size(), 2u);
  // As a kill mid-write would leave it: the last row cut in half, no newline.
  std::ifstream in(csv);
  std::stringstream text;
  text << in.rdbuf();
  const std::string whole = text.str();
  const size_t last = whole.rfind('\n', whole.size() - 2);
  const std::string torn = whole.substr(0, last + 1 + (whole.size() - last) / 2);
  std::ofstream(csv, std::ios::trunc) << torn;
  EXPECT_THROW(ReadResultCsv(csv), std::runtime_error);  // unreadable as it is
  Simulate(args);
  const std::vector<ResultRow> resumed = ReadResultCsv(csv);
  ASSERT_EQ(resumed.size(), 2u);
  EXPECT_EQ(resumed[0].scenario_id, complete[0].scenario_id);           // the finished row was kept
  EXPECT_DOUBLE_EQ(resumed[1].scores.score, complete[1].scores.score);  // the torn one rerun
}

TEST_F(SimulateRefinerTest, BadRefinerFailsBeforeAnyRow) {
  const std::string out = (dir_ / "bad").string();
  EXPECT_THROW(
      Simulate({"simulate", "--suite", (dir_ / "suite").string(), "--planner", "constant_velocity",
                "--refiner", "pdm", "--out", out, "refiner.pdm.speed_fractionz=[0.5]"}),
      ConfigError);
  EXPECT_FALSE(fs::exists(out + "/results.csv"));
}

}  // namespace
}  // namespace g2dp
