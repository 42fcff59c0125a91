#include <gtest/gtest.h>

#include <cmath>

#include "occupancy/constant_velocity_predictor.h"
#include "occupancy/cost_volume_builder.h"
#include "occupancy/log_input.h"
#include "occupancy/occupancy_margin.h"
#include "occupancy/oracle_predictor.h"
#include "tests/occupancy/scene_util.h"

namespace g2dp {
namespace {

using occupancy_test::EgoOnlyInput;
using occupancy_test::Observed;

struct Moments {
  double mass = 0.0, x = 0.0, y = 0.0, var = 0.0, max = 0.0;
};

// Probability mass (m^2), centroid and spread of one slice.
Moments SliceMoments(const GridSpec& g, const float* slice) {
  Moments m;
  const double area = g.resolution * g.resolution;
  for (int j = 0; j < g.size_y; ++j) {
    for (int i = 0; i < g.size_x; ++i) {
      const double p = slice[j * g.size_x + i];
      m.mass += p * area;
      m.x += p * area * g.CellCenterX(i);
      m.y += p * area * g.CellCenterY(j);
      m.max = std::max(m.max, p);
    }
  }
  m.x /= m.mass;
  m.y /= m.mass;
  for (int j = 0; j < g.size_y; ++j) {
    for (int i = 0; i < g.size_x; ++i) {
      const double p = slice[j * g.size_x + i] * area;
      m.var += p * (std::pow(g.CellCenterX(i) - m.x, 2) + std::pow(g.CellCenterY(j) - m.y, 2));
    }
  }
  m.var /= m.mass;
  return m;
}

TEST(ConstantVelocityTest, MassMovesAlongTheVelocityInTheEgoFrame) {
  ConstantVelocityPredictor predictor{ConstantVelocityOptions{}};
  // Ego facing global +y; the agent 10 m ahead moves along global +y at 8 m/s, i.e. ego +x.
  PlannerInput input = EgoOnlyInput(Pose2{3.0, -2.0, kPi / 2});
  input.agents.push_back(Observed(1, AgentType::kVehicle, 3.0, 8.0, kPi / 2, 0.0, 8.0));
  std::vector<float> occ;
  predictor.Predict(input, &occ);
  const GridSpec& g = predictor.grid();
  ASSERT_EQ(occ.size(), static_cast<size_t>(30 * g.cells()));
  for (float p : occ) {
    ASSERT_GE(p, 0.0f);
    ASSERT_LE(p, 1.0f);
  }
  double previous_var = 0.0, previous_max = 2.0;
  for (int tau : {1, 10, 20, 30}) {
    const Moments m = SliceMoments(g, occ.data() + (tau - 1) * g.cells());
    const double t = 0.1 * tau;
    EXPECT_NEAR(m.x, 10.0 + 8.0 * t, 0.05) << "tau " << tau;
    EXPECT_NEAR(m.y, 0.0, 0.05);
    // The Gaussian blur preserves the footprint's area (4.5 m x 2 m).
    EXPECT_NEAR(m.mass, 9.0, 0.3) << "tau " << tau;
    EXPECT_GT(m.var, previous_var);
    EXPECT_LT(m.max, previous_max + 1e-9);
    previous_var = m.var;
    previous_max = m.max;
  }
}

TEST(ConstantVelocityTest, YawRateBendsThePredictionAndStaticAgentsStay) {
  ConstantVelocityPredictor predictor{ConstantVelocityOptions{}};
  PlannerInput input = EgoOnlyInput(Pose2{0, 0, 0});
  // Turning left at 0.3 rad/s while driving +x at 6 m/s; a parked car at (-10, 8).
  input.agents.push_back(
      Observed(1, AgentType::kVehicle, 5.0, 0.0, 0.0, 6.0, 0.0, 4.5, 2.0, 21, 0.3));
  input.agents.push_back(
      Observed(2, AgentType::kStaticObject, -10.0, 8.0, 0.0, 0.0, 0.0, 2.0, 2.0));
  std::vector<float> occ;
  predictor.Predict(input, &occ);
  const GridSpec& g = predictor.grid();
  const float* last = occ.data() + 29 * g.cells();
  // CTRV after 3 s: (5 + 20 sin 0.9, 20 (1 - cos 0.9)) = (20.67, 7.57).
  auto at = [&](const float* s, double x, double y) {
    return s[static_cast<int>((y + 50) / 0.5) * g.size_x + static_cast<int>((x + 50) / 0.5)];
  };
  EXPECT_GT(at(last, 20.67, 7.57), 0.3f);
  EXPECT_LT(at(last, 23.0, 0.0), 0.01f);  // where a straight-line prediction would be
  EXPECT_GT(at(last, -10.0, 8.0), 0.9f);
  EXPECT_GT(at(occ.data(), -10.0, 8.0), 0.9f);
}

TEST(ConstantVelocityTest, OverlappingAgentsCombineAsIndependentEvents) {
  ConstantVelocityPredictor predictor{ConstantVelocityOptions{}};
  PlannerInput one = EgoOnlyInput(Pose2{0, 0, 0});
  one.agents.push_back(Observed(1, AgentType::kPedestrian, 5.0, 0.0, 0.0, 0, 0, 0.6, 0.6));
  PlannerInput two = one;
  two.agents.push_back(Observed(2, AgentType::kPedestrian, 5.0, 0.0, 0.0, 0, 0, 0.6, 0.6));
  std::vector<float> a, b;
  predictor.Predict(one, &a);
  predictor.Predict(two, &b);
  const int cell = 100 * predictor.grid().size_x + 110;  // (5.25, 0.25)
  const float p = a[29 * predictor.grid().cells() + cell];
  EXPECT_GT(p, 0.05f);
  EXPECT_NEAR(b[29 * predictor.grid().cells() + cell], 1 - (1 - p) * (1 - p), 1e-5);
}

TEST(OracleTest, SlicesAreTheLoggedFutureFootprints) {
  Scenario scenario = occupancy_test::StraightRoadScenario(40);
  scenario.agents.push_back(occupancy_test::ConstantVelocityAgent(scenario, 7, AgentType::kVehicle,
                                                                  20.0, 3.5, 10.0, 0.0, 0.0));
  const int frame = scenario.start_frame() + 15;  // t = 1.5 s, ego at x = 7.5
  const PlannerInput input = LogPlannerInput(scenario, frame);
  OraclePredictor oracle{OraclePredictorOptions{}};
  std::vector<float> occ;
  oracle.Predict(input, &occ);
  const GridSpec& g = oracle.grid();
  for (int tau : {1, 10, 20}) {
    // Agent at global x = 20 + 10 t, t = 1.5 + 0.1 tau, in the frame of the current ego (x = 7.5).
    const double t = 1.5 + 0.1 * tau;
    const double ex = 20.0 + 10.0 * t - 7.5;
    const Moments m = SliceMoments(g, occ.data() + (tau - 1) * g.cells());
    EXPECT_NEAR(m.x, ex, 0.26) << "tau " << tau;
    EXPECT_NEAR(m.y, 3.5, 0.26);
    EXPECT_NEAR(m.mass, 9.0, 0.3);
    EXPECT_EQ(m.max, 1.0);
  }
  // 40 future frames: slices past frame 60 (tau > 25) are empty.
  for (int c = 0; c < g.cells(); ++c) ASSERT_EQ(occ[29 * g.cells() + c], 0.0f);
  PlannerInput honest = input;
  honest.scenario = nullptr;
  EXPECT_THROW(oracle.Predict(honest, &occ), std::invalid_argument);
}

TEST(RegistryTest, BuiltinPredictorsByNameWithOptionChecks) {
  OccupancyPredictorRegistry registry("occupancy predictor");
  RegisterBuiltinOccupancyPredictors(registry);
  EXPECT_EQ(registry.Names(), (std::vector<std::string>{"constant_velocity", "oracle", "unet"}));
  const ConfigNode node =
      ConfigNode::FromString("grid: {grid: {size_x: 64, size_y: 32}}\nsigma0: 0.5");
  auto cv = registry.Create("constant_velocity", node);
  EXPECT_EQ(cv->name(), "constant_velocity");
  EXPECT_EQ(cv->grid().size_x, 64);
  EXPECT_EQ(cv->grid().size_y, 32);
  try {
    registry.Create("constant_velocty", ConfigNode());
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'constant_velocity'"), std::string::npos);
  }
  EXPECT_THROW(registry.Create("oracle", ConfigNode::FromString("shift_bit: 2")), ConfigError);
  EXPECT_THROW(registry.Create("unet", ConfigNode::FromString("checkpoint: /nonexistent/x")),
               std::runtime_error);
}

TEST(CostVolumeBuilderTest, MarginWidensTheOccupancyBeforeTheFusion) {
  Scenario scenario = occupancy_test::StraightRoadScenario();
  scenario.agents.push_back(occupancy_test::ConstantVelocityAgent(scenario, 3, AgentType::kVehicle,
                                                                  15.0, 0.0, 4.0, 0.0, 0.0));
  const PlannerInput input = LogPlannerInput(scenario, scenario.start_frame());
  ConstantVelocityPredictor plain_predictor{ConstantVelocityOptions{}};
  ConstantVelocityPredictor margin_predictor{ConstantVelocityOptions{}};
  CostVolumeOptions options;
  CostVolumeBuilder plain(&plain_predictor, options);
  options.margin = 2.0;
  CostVolumeBuilder widened(&margin_predictor, options);
  const auto a = plain.Build(input);
  const auto b = widened.Build(input);
  std::vector<float> expected = plain.last_occupancy();
  ApplyOccupancyMargin(a->spec(), plain_predictor.num_slices(), 2.0, &expected);
  EXPECT_EQ(widened.last_occupancy(), expected);
  // 1 m beside the agent's side (y = 1 + 1): nearly free without the margin, costly with it;
  // on the agent and 2 m beyond the margin the same.
  EXPECT_LT(a->Query(1, 15.0, 2.0).value, 0.06);
  EXPECT_GT(b->Query(1, 15.0, 2.0).value, 0.15);
  EXPECT_NEAR(a->Query(1, 15.0, 0.0).value, b->Query(1, 15.0, 0.0).value, 1e-6);
  EXPECT_NEAR(a->Query(1, 15.0, 4.0).value, b->Query(1, 15.0, 4.0).value, 1e-6);
  options.margin = -1.0;
  EXPECT_THROW(CostVolumeBuilder(&margin_predictor, options), std::invalid_argument);
}

TEST(CostVolumeBuilderTest, FusesPredictionAndRouteAndReusesItsVolume) {
  Scenario scenario = occupancy_test::StraightRoadScenario();
  scenario.agents.push_back(occupancy_test::ConstantVelocityAgent(scenario, 3, AgentType::kVehicle,
                                                                  15.0, 0.0, 4.0, 0.0, 0.0));
  const PlannerInput input = LogPlannerInput(scenario, scenario.start_frame());
  ConstantVelocityPredictor predictor{ConstantVelocityOptions{}};
  CostVolumeOptions options;
  options.refresh_calls = 1;  // every call predicts into the reused storage
  CostVolumeBuilder builder(&predictor, options);
  const CostVolume* first_address = nullptr;
  {
    const auto volume = builder.Build(input);
    first_address = volume.get();
    const GridSpec& g = volume->spec();
    for (int tau : {1, 30}) {
      for (int c = 0; c < g.cells(); c += 97) {
        const double expected = 0.95 * builder.last_occupancy()[(tau - 1) * g.cells() + c] +
                                0.05 * builder.last_route_map()[c];
        ASSERT_NEAR(volume->slice(tau)[c], expected, 1e-6);
      }
    }
    // The agent ahead on the route costs more than free road beside it.
    EXPECT_GT(volume->Query(1, 15.4, 0.0).value, 0.5);
    EXPECT_LT(volume->Query(1, 5.0, 0.0).value, 0.05);
  }
  const auto again = builder.Build(input);
  EXPECT_EQ(again.get(), first_address);  // nobody held the first volume: storage reused
  // `again` is still held: the next build must not overwrite it.
  const auto third = builder.Build(input);
  EXPECT_NE(third.get(), again.get());
}

// Centroid and mass of psi sampled every 0.25 m over [x0, x1] x [y0, y1] of slice tau.
Moments SampledMoments(const CostVolume& v, double tau, double x0, double x1, double y0,
                       double y1) {
  Moments m;
  for (double x = x0; x <= x1; x += 0.25) {
    for (double y = y0; y <= y1; y += 0.25) {
      const double p = v.Query(tau, x, y).value;
      m.mass += p * 0.0625;
      m.x += p * x * 0.0625;
      m.y += p * y * 0.0625;
    }
  }
  m.x /= m.mass;
  m.y /= m.mass;
  return m;
}

// refresh_calls 3 with oracle occupancy (gamma 1): calls 2 and 3 reuse call 1's prediction,
// reframed into their ego frames; a vehicle at 10 m/s seen by an ego at 5 m/s is where the
// fresh prediction of the later call puts it (to the raster's half cell), and call 4 predicts.
TEST(CostVolumeBuilderTest, ReusedPredictionFollowsAMovingAgentInTheLaterEgoFrame) {
  Scenario scenario = occupancy_test::StraightRoadScenario(60);
  scenario.agents.push_back(occupancy_test::ConstantVelocityAgent(scenario, 7, AgentType::kVehicle,
                                                                  20.0, 3.5, 10.0, 0.0, 0.0));
  OraclePredictor oracle{OraclePredictorOptions{}}, fresh_oracle{OraclePredictorOptions{}};
  CostVolumeOptions options;
  options.gamma = 1.0;
  options.refresh_calls = 3;
  CostVolumeBuilder builder(&oracle, options);
  CostVolumeOptions every_call = options;
  every_call.refresh_calls = 1;
  CostVolumeBuilder fresh(&fresh_oracle, every_call);
  const int f0 = scenario.start_frame() + 5;
  for (int call = 0; call < 4; ++call) {
    const PlannerInput input = LogPlannerInput(scenario, f0 + call);
    const auto reused = builder.Build(input);
    const auto own = fresh.Build(input);
    EXPECT_EQ(builder.last_reused(), call == 1 || call == 2) << call;
    EXPECT_EQ(builder.predictions(), call < 3 ? 1 : 2);
    EXPECT_EQ(fresh.predictions(), call + 1);
    // The agent in the frame of the ego now (time t0): x = 20 + 10 (t0 + 0.1 tau) - 5 t0.
    const double t0 = 0.1 * (f0 + call - scenario.start_frame());
    for (int tau : {1, 5, 10, 20}) {
      const Moments want = SampledMoments(*own, tau, 10.0, 48.0, 0.0, 7.0);
      const Moments got = SampledMoments(*reused, tau, 10.0, 48.0, 0.0, 7.0);
      EXPECT_NEAR(want.x, 20.0 + 10.0 * (t0 + 0.1 * tau) - 5.0 * t0, 0.3) << call << " " << tau;
      EXPECT_NEAR(got.x, want.x, 0.3) << call << " " << tau;
      EXPECT_NEAR(got.y, want.y, 0.3) << call << " " << tau;
      EXPECT_NEAR(got.mass, want.mass, 0.1 * want.mass) << call << " " << tau;
    }
    if (call == 2) {  // the same slices read without frame and time shift: 1 m off
      const auto naive = reused->Reframed(Pose2{}, 0.0);
      const Moments stale = SampledMoments(*naive, 5, 10.0, 45.0, 0.0, 7.0);
      EXPECT_GT(std::abs(stale.x - SampledMoments(*own, 5, 10.0, 45.0, 0.0, 7.0).x), 0.7);
    }
  }
  builder.Reset();
  builder.Build(LogPlannerInput(scenario, f0 + 4));
  EXPECT_FALSE(builder.last_reused());
  EXPECT_EQ(builder.predictions(), 3);
  // Time going backwards (a replay) predicts anew.
  builder.Build(LogPlannerInput(scenario, f0 + 2));
  EXPECT_FALSE(builder.last_reused());
}

TEST(CostVolumeBuilderTest, RefreshCallsBelowOneIsAnErrorNamingTheKey) {
  CostVolumeOptions options;
  options.refresh_calls = 0;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("refresh_calls must be >= 1, got 0"), std::string::npos) << error;
  OraclePredictor oracle{OraclePredictorOptions{}};
  EXPECT_THROW(CostVolumeBuilder(&oracle, options), std::invalid_argument);
  try {
    ReadOptions<CostVolumeOptions>(ConfigNode::FromString("refresh_calls: -2"));
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("refresh_calls must be >= 1, got -2"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace g2dp
