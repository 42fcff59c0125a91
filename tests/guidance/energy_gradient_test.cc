// Every registered energy term (every file of guidance/terms/), built with its default options from
// a synthetic context holding only what the term declares it needs, passes the finite-difference
// gradient checker at random trajectories. A new term is checked here without a new test.
//
// Terms whose gradient is a designed surrogate (SurrogateGradientTerm, e.g. `sparse`) are checked
// through Linearised(x): the energy with the surrogate frozen at x, whose value and gradient at x
// must equal the term's own. (The maths inside the surrogate has its own test.)
#include <gtest/gtest.h>

#include "core/energy.h"
#include "guidance/energy_registry.h"
#include "guidance/surrogate_energy.h"
#include "tests/guidance/guidance_test_util.h"

namespace g2dp {
namespace {

using testing::Energies;

// `full` with every member a consumer did not declare removed, as PlanningContext builds it.
EnergyContext OnlyWhatIsNeeded(EnergyContext full, const ContextNeeds& needs) {
  if (!needs.cost_volume) full.cost_volume.reset();
  if (!needs.oracle_futures) full.oracle_futures.reset();
  if (!needs.predicted_futures) full.predicted_futures.reset();
  if (!needs.map) {
    full.map.reset();
    full.speed_limit = 0.0;
  }
  return full;
}

class EnergyGradientTest : public ::testing::TestWithParam<std::string> {};

TEST_P(EnergyGradientTest, AnalyticGradientMatchesFiniteDifferences) {
  int nonzero = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const auto builder = Energies().Create(GetParam(), ConfigNode());
    const EnergyContext ctx = OnlyWhatIsNeeded(testing::MakeCheckContext(seed), builder->needs());
    std::unique_ptr<EnergyTerm> term = builder->Build(ctx);
    const Trajectory x = testing::RandomTrajectory(100 + seed);
    double value = 0.0;
    TrajectoryGradient grad;
    ASSERT_TRUE(term->Evaluate(x, &value, &grad)) << GetParam() << " seed " << seed;
    ASSERT_EQ(grad.rows(), x.size());
    if (grad.norm() > 0.0) ++nonzero;

    const EnergyTerm* checked = term.get();
    std::unique_ptr<EnergyTerm> linearised;
    if (const auto* surrogate = dynamic_cast<const SurrogateGradientTerm*>(term.get())) {
      linearised = surrogate->Linearised(x);
      ASSERT_NE(linearised, nullptr);
      double lin_value = 0.0;
      TrajectoryGradient lin_grad;
      ASSERT_TRUE(linearised->Evaluate(x, &lin_value, &lin_grad));
      EXPECT_NEAR(lin_value, value, 1e-9 * (1.0 + std::abs(value)));
      EXPECT_TRUE(lin_grad.isApprox(grad)) << GetParam();
      checked = linearised.get();
    }
    const GradientCheckResult check = CheckEnergyGradient(*checked, x, 1e-6, 1e-5, 1e-4);
    EXPECT_TRUE(check.ok) << GetParam() << " seed " << seed << ": " << check.message << " (pose "
                          << check.worst_pose << ", component " << check.worst_component << ", abs "
                          << check.max_abs_error << ")";
  }
  // The check context is built so that every term is active somewhere.
  EXPECT_GE(nonzero, 3) << GetParam() << " had a zero gradient at most random trajectories";
}

INSTANTIATE_TEST_SUITE_P(AllRegisteredTerms, EnergyGradientTest,
                         ::testing::ValuesIn(Energies().Names()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

TEST(EnergyRegistryTest, HasTheBuiltinTerms) {
  for (const char* name : {"grid", "sparse", "drivable_area", "route", "speed_limit", "comfort",
                           "pedestrian_clearance"}) {
    EXPECT_TRUE(Energies().Contains(name)) << name;
  }
}

TEST(EnergyRegistryTest, TermListErrorsNameTheEntry) {
  const ConfigNode bad_name = ConfigNode::FromString("terms:\n  - {name: gird}\n", "g.yaml");
  try {
    ReadEnergyTermSpecs(bad_name.Child("terms"), Energies());
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'grid'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("g.yaml"), std::string::npos) << e.what();
  }
  const ConfigNode bad_key = ConfigNode::FromString("terms:\n  - {name: grid, wieght: 2}\n");
  EXPECT_THROW(ReadEnergyTermSpecs(bad_key.Child("terms"), Energies()), ConfigError);
  // Options are parsed when the list is read (once per planner), not per call.
  const ConfigNode bad_option =
      ConfigNode::FromString("terms:\n  - {name: grid, options: {aggregation: median}}\n");
  EXPECT_THROW(ReadEnergyTermSpecs(bad_option.Child("terms"), Energies()), ConfigError);
  const ConfigNode bad_value =
      ConfigNode::FromString("terms:\n  - {name: grid, options: {k: 0}}\n");
  EXPECT_THROW(ReadEnergyTermSpecs(bad_value.Child("terms"), Energies()), ConfigError);
}

TEST(EnergyRegistryTest, TermsDeclareWhatTheyRead) {
  const auto needs = [](const std::string& yaml) {
    return NeedsOf(ReadEnergyTermSpecs(ConfigNode::FromString(yaml).Child("terms"), Energies()));
  };
  EXPECT_EQ(needs("terms: [{name: grid}]").ToString(), "cost_volume");
  EXPECT_EQ(needs("terms: [{name: comfort}]").ToString(), "nothing");
  EXPECT_EQ(needs("terms: [{name: sparse}]").ToString(), "predicted_futures");
  EXPECT_EQ(needs("terms: [{name: sparse, options: {neighbours: oracle}}]").ToString(),
            "oracle_futures");
  EXPECT_EQ(needs("terms: [{name: drivable_area}, {name: route}]").ToString(), "map");
  EXPECT_EQ(needs("terms: [{name: speed_limit}]").ToString(), "map");
  EXPECT_EQ(needs("terms: [{name: speed_limit, options: {limit: 10}}]").ToString(), "nothing");
  EXPECT_EQ(needs("terms: [{name: grid}, {name: pedestrian_clearance}]").ToString(),
            "cost_volume, predicted_futures");
}

TEST(EnergyRegistryTest, ATermMissingWhatItNeedsIsAClearError) {
  const auto grid = Energies().Create("grid", ConfigNode());
  EXPECT_THROW(grid->Build(EnergyContext{}), std::invalid_argument);
  const auto sparse = Energies().Create("sparse", ConfigNode());
  EXPECT_THROW(sparse->Build(EnergyContext{}), std::invalid_argument);
}

TEST(EnergyRegistryTest, WeightedSumFromConfigReportsEachTerm) {
  const ConfigNode node = ConfigNode::FromString(
      "terms:\n  - {name: comfort, weight: 2.0}\n  - {name: speed_limit, weight: 0.5}\n");
  const EnergyContext ctx = testing::MakeCheckContext(3);
  auto sum = BuildWeightedSum(ctx, ReadEnergyTermSpecs(node.Child("terms"), Energies()));
  const Trajectory x = testing::RandomTrajectory(7);
  double total = 0.0;
  ASSERT_TRUE(sum->Evaluate(x, &total, nullptr));
  ASSERT_EQ(sum->last_values().size(), 2u);
  EXPECT_NEAR(total, 2.0 * sum->last_values()[0] + 0.5 * sum->last_values()[1], 1e-12);
  EXPECT_GT(sum->last_values()[0], 0.0);
}

}  // namespace
}  // namespace g2dp
