// The worked example of docs/extending.md: pedestrian_clearance, a term written in one file
// (guidance/terms/pedestrian_clearance.cc) and reached only through the registry. Known values,
// the margin, which road users count, what it declares it needs, and bad options. (Its gradient is
// checked with every other term in energy_gradient_test.cc.)
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "guidance/energy_registry.h"
#include "tests/guidance/guidance_test_util.h"

namespace g2dp {
namespace {

using testing::Energies;

// A context with one standing road user of `type` at (x, y) (a 0.6 m square) and the default
// Pacifica; the ego trajectory stands still at the origin, heading 0.
EnergyContext OneUser(AgentType type, double x, double y) {
  EnergyContext ctx;
  ctx.dt = 0.1;
  NeighbourFuture user;
  user.id = 7;
  user.type = type;
  for (int tau = 0; tau <= 30; ++tau) {
    user.boxes.push_back(OrientedBox{Vec2(x, y), 0.0, 0.6, 0.6});
    user.valid.push_back(true);
  }
  ctx.predicted_futures =
      std::make_shared<const std::vector<NeighbourFuture>>(std::vector<NeighbourFuture>{user});
  return ctx;
}

Trajectory Standing(int poses = 31) {
  Trajectory t;
  t.dt = 0.1;
  t.poses.assign(poses, Pose2{0.0, 0.0, 0.0});
  return t;
}

double EnergyOf(const EnergyContext& ctx, const Trajectory& x, const std::string& options = "{}") {
  const auto term = Energies().Create("pedestrian_clearance", ConfigNode::FromString(options));
  double value = -1.0;
  EXPECT_TRUE(term->Build(ctx)->Evaluate(x, &value, nullptr));
  return value;
}

TEST(PedestrianClearanceTest, KnownValueBesideTheEgo) {
  // Pacifica (L = 5.176, W = 2.297): n = ceil(L / W) = 3 discs of radius r_e = hypot(L / 6, W / 2)
  // centred rear_axle_to_center - L / 2 + (2i + 1) L / 6 ahead of the rear axle.
  const VehicleParameters v;
  const double length = v.length(), width = v.width;
  const double r_e = std::hypot(length / 6.0, width / 2.0);
  const double first = v.rear_axle_to_center() - length / 2.0 + length / 6.0;
  // A pedestrian 2 m to the left of the middle disc centre: gap 2 - r_e - 0.3, margin 1.5.
  const double middle = first + length / 3.0;
  const EnergyContext ctx = OneUser(AgentType::kPedestrian, middle, 2.0);
  double expected = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double o = first + i * length / 3.0;
    const double d = std::hypot(o - middle, 2.0) - r_e - 0.3;
    expected += std::pow(std::max(0.0, 1.5 - d), 2);
  }
  EXPECT_NEAR(EnergyOf(ctx, Standing()), 30 * expected, 1e-9);  // poses 1..30
  EXPECT_GT(expected, 0.0);
}

TEST(PedestrianClearanceTest, ZeroBeyondTheMarginAndForVehicles) {
  EXPECT_EQ(EnergyOf(OneUser(AgentType::kPedestrian, 1.5, 8.0), Standing()), 0.0);
  EXPECT_EQ(EnergyOf(OneUser(AgentType::kVehicle, 1.5, 2.0), Standing()), 0.0);
  EXPECT_EQ(EnergyOf(OneUser(AgentType::kStaticObject, 1.5, 2.0), Standing()), 0.0);
  EXPECT_GT(EnergyOf(OneUser(AgentType::kBicycle, 1.5, 2.0), Standing()), 0.0);
  // A larger margin reaches farther.
  EXPECT_GT(EnergyOf(OneUser(AgentType::kPedestrian, 1.5, 5.0), Standing(), "{margin: 4.0}"), 0.0);
}

TEST(PedestrianClearanceTest, GradientPushesAwayFromTheRoadUser) {
  const EnergyContext ctx = OneUser(AgentType::kPedestrian, 2.0, 2.0);
  const auto term = Energies().Create("pedestrian_clearance", ConfigNode())->Build(ctx);
  double value = 0.0;
  TrajectoryGradient grad;
  ASSERT_TRUE(term->Evaluate(Standing(), &value, &grad));
  EXPECT_EQ(grad.row(0).norm(), 0.0);  // pose 0 is the current state
  EXPECT_GT(grad(5, 1), 0.0);          // dE/dy > 0: descending moves the ego right, away
}

TEST(PedestrianClearanceTest, DeclaresTheFuturesItReadsAndRejectsBadOptions) {
  EXPECT_EQ(Energies().Create("pedestrian_clearance", ConfigNode())->needs().ToString(),
            "predicted_futures");
  EXPECT_EQ(Energies()
                .Create("pedestrian_clearance", ConfigNode::FromString("{neighbours: oracle}"))
                ->needs()
                .ToString(),
            "oracle_futures");
  EXPECT_THROW(Energies().Create("pedestrian_clearance", ConfigNode::FromString("{margin: -1}")),
               ConfigError);
  EXPECT_THROW(Energies().Create("pedestrian_clearance", ConfigNode::FromString("{neighbors: x}")),
               ConfigError);
  EXPECT_THROW(Energies().Create("pedestrian_clearance", ConfigNode())->Build(EnergyContext{}),
               std::invalid_argument);
}

}  // namespace
}  // namespace g2dp
