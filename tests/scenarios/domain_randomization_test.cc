// Procedural domain randomisation: the coarsening keeps the geometry within its tolerance and
// no segment above its spacing, thinning keeps the vehicles a situation needs, tracking noise has
// the drawn spread, the identity changes nothing, and a randomised suite draws what it says.
#include "scenarios/domain_randomization.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "scenarios/scenario_generator.h"
#include "scenarios/scenario_io.h"
#include "scenarios/suites.h"

namespace g2dp {
namespace {

double DistanceToPolyline(const Vec2& p, const std::vector<Vec2>& line) {
  double best = 1e18;
  for (size_t i = 1; i < line.size(); ++i) {
    const Vec2 ab = line[i] - line[i - 1];
    const double t = std::clamp((p - line[i - 1]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (p - (line[i - 1] + t * ab)).norm());
  }
  return best;
}

TEST(CoarsenPolyline, StraightLineBecomesEqualSegmentsNoLongerThanTheSpacing) {
  std::vector<Vec2> line;
  for (int i = 0; i <= 100; ++i) line.push_back({1.0 * i, 2.0});
  const std::vector<Vec2> coarse = CoarsenPolyline(line, 0.05, 20.0);
  ASSERT_EQ(coarse.size(), 6u);  // 100 m in 5 segments of 20 m
  for (size_t i = 0; i < coarse.size(); ++i) {
    EXPECT_NEAR(coarse[i].x(), 20.0 * i, 1e-9);
    EXPECT_NEAR(coarse[i].y(), 2.0, 1e-12);
  }
  // A spacing that does not divide the length: 100 m in 8 segments of 12.5 m.
  const std::vector<Vec2> odd = CoarsenPolyline(line, 0.05, 13.0);
  ASSERT_EQ(odd.size(), 9u);
  EXPECT_NEAR(odd[1].x(), 12.5, 1e-9);
}

TEST(CoarsenPolyline, ArcStaysWithinToleranceWithFewerPoints) {
  std::vector<Vec2> arc;
  const double radius = 30.0;
  for (int i = 0; i <= 200; ++i) {
    const double a = 1.5 * i / 200.0;
    arc.push_back({radius * std::sin(a), radius * (1.0 - std::cos(a))});
  }
  for (double tolerance : {0.02, 0.1, 0.5}) {
    const std::vector<Vec2> coarse = CoarsenPolyline(arc, tolerance, 100.0);
    EXPECT_LT(coarse.size(), arc.size());
    EXPECT_EQ(coarse.front(), arc.front());
    EXPECT_EQ(coarse.back(), arc.back());
    double worst = 0.0;
    for (const Vec2& p : arc) worst = std::max(worst, DistanceToPolyline(p, coarse));
    EXPECT_LE(worst, tolerance + 1e-9) << "tolerance " << tolerance;
    // Sagitta of a chord c on radius r: c^2 / (8 r) <= tolerance, so c <= sqrt(8 r tol); the
    // simplification should not keep chords much shorter than half that.
    const double chord = std::sqrt(8.0 * radius * tolerance);
    EXPECT_LE(coarse.size(), static_cast<size_t>(2.0 * 45.0 / chord) + 2) << tolerance;
  }
  EXPECT_EQ(CoarsenPolyline({{0, 0}}, 0.1, 5.0).size(), 1u);
}

Actor VehicleWithId(int id) {
  Actor a;
  a.id = id;
  return a;
}

TEST(ThinTraffic, KeepsScriptedAndFactVehiclesAndDropsAboutTheRest) {
  std::vector<Actor> vehicles;
  for (int id = 1; id <= 400; ++id) vehicles.push_back(VehicleWithId(id));
  vehicles[0].stop_time = 3.0;
  vehicles[1].cut_in_time = 2.0;
  vehicles[2].stationary = true;
  ScenarioFacts facts;
  facts.lead_id = 10;
  facts.parked_id = 11;
  facts.bay_vehicle_ids = {12};
  ThinTraffic(&vehicles, facts, 0.25, 7);
  auto has = [&](int id) {
    return std::any_of(vehicles.begin(), vehicles.end(),
                       [&](const Actor& a) { return a.id == id; });
  };
  for (int id : {1, 2, 3, 10, 11, 12}) EXPECT_TRUE(has(id)) << id;
  EXPECT_GT(vehicles.size(), 70u);  // 6 + 0.25 * 394 = 104.5 expected
  EXPECT_LT(vehicles.size(), 140u);
  std::vector<Actor> all(5, VehicleWithId(1));
  ThinTraffic(&all, facts, 1.0, 7);
  EXPECT_EQ(all.size(), 5u);
}

TEST(AddTrackingNoise, SpreadMatchesSigmaAndInvalidStatesStay) {
  std::vector<Agent> agents(1);
  agents[0].states.resize(20000);
  for (size_t k = 0; k < agents[0].states.size(); ++k) {
    agents[0].states[k].valid = k % 2 == 0;
    agents[0].states[k].x = 5.0;
  }
  AddTrackingNoise(&agents, 0.1, 3);
  double sum = 0.0, sum2 = 0.0, heading2 = 0.0;
  int n = 0;
  for (const AgentState& s : agents[0].states) {
    if (!s.valid) {
      EXPECT_EQ(s.x, 5.0);
      EXPECT_EQ(s.heading, 0.0);
      continue;
    }
    sum += s.x - 5.0;
    sum2 += (s.x - 5.0) * (s.x - 5.0);
    heading2 += s.heading * s.heading;
    ++n;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.005);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.1, 0.005);
  EXPECT_NEAR(std::sqrt(heading2 / n), 0.05, 0.003);
}

TEST(DomainRandomization, IdentityDrawsNothingAndBadRangesAreNamed) {
  const DomainRandomization identity;
  EXPECT_FALSE(identity.enabled());
  const SceneRandomization r = DrawSceneRandomization(identity, 123);
  EXPECT_EQ(r.lane_width, 0.0);
  EXPECT_EQ(r.vehicle_keep, 1.0);
  EXPECT_EQ(r.map_spacing, 0.0);
  EXPECT_EQ(r.position_noise, 0.0);

  std::string error;
  DomainRandomization bad;
  bad.lane_width_min = 4.0;
  bad.lane_width_max = 3.0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("lane_width_min"), std::string::npos) << error;
  bad = DomainRandomization();
  bad.vehicle_keep_min = -0.1;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("vehicle_keep"), std::string::npos) << error;
  bad = DomainRandomization();
  bad.position_noise_max = 2.0;
  GeneratorOptions options;
  options.randomization = bad;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("position_noise_max"), std::string::npos) << error;
  EXPECT_THROW(GenerateScenario(options, "following_lane_with_lead", "x", 1),
               std::invalid_argument);
}

TEST(DomainRandomization, RandomisedSuiteDrawsItsWidthsAndCoarseMaps) {
  const SuiteSpec spec = BuiltinSuite("train_dr");
  const DomainRandomization& dr = spec.generator.randomization;
  ASSERT_TRUE(dr.enabled());
  EXPECT_EQ(SuiteEntries(spec).size(), SuiteEntries(BuiltinSuite("train")).size());
  int coarse = 0;
  double width_lo = 1e9, width_hi = 0.0;
  for (int i = 0; i < 6; ++i) {
    const std::string id = "train_dr_changing_lane_000" + std::to_string(i);
    const GeneratedScenario g = GenerateScenario(spec.generator, "changing_lane", id, spec.seed);
    EXPECT_TRUE(g.scenario.HasTag("domain_randomized"));
    const Lane& lane = g.scenario.map.lanes.front();
    width_lo = std::min(width_lo, lane.width);
    width_hi = std::max(width_hi, lane.width);
    EXPECT_GE(lane.width, dr.lane_width_min - 1e-9);
    EXPECT_LE(lane.width, dr.lane_width_max + 1e-9);
    double longest = 0.0;
    const std::vector<Vec2>& p = lane.centerline.points();
    for (size_t k = 1; k < p.size(); ++k) longest = std::max(longest, (p[k] - p[k - 1]).norm());
    EXPECT_LE(longest, dr.map_spacing_max + 1e-9);
    if (longest > 1.5) ++coarse;
    // Same (seed, id, type): the same bytes.
    const GeneratedScenario again =
        GenerateScenario(spec.generator, "changing_lane", id, spec.seed);
    EXPECT_EQ(ScenarioToJson(g.scenario).dump(), ScenarioToJson(again.scenario).dump());
  }
  EXPECT_GT(width_hi - width_lo, 0.1);  // the width is drawn, not fixed
  EXPECT_GE(coarse, 2);                 // map_share 0.8 of 6 scenes
}

}  // namespace
}  // namespace g2dp
