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

// The IsValid error of `options`, "" when they are valid.
std::string ErrorOf(const DomainRandomization& options) {
  std::string error;
  return options.IsValid(&error) ? "" : error;
}

TEST(DomainRandomization, IdentityDrawsNothingAndBadRangesAreNamed) {
  const DomainRandomization identity;
  EXPECT_FALSE(identity.enabled());
  const SceneRandomization r = DrawSceneRandomization(identity, 123);
  EXPECT_EQ(r.lane_width, 0.0);
  EXPECT_EQ(r.vehicle_keep, 1.0);
  EXPECT_EQ(r.map_spacing, 0.0);
  EXPECT_EQ(r.position_noise, 0.0);

  DomainRandomization bad;
  bad.lane_width_min = 4.0;
  bad.lane_width_max = 3.0;
  EXPECT_NE(ErrorOf(bad).find("lane_width_min"), std::string::npos) << ErrorOf(bad);
  bad = DomainRandomization();
  bad.vehicle_keep_min = -0.1;
  EXPECT_NE(ErrorOf(bad).find("vehicle_keep"), std::string::npos) << ErrorOf(bad);
  std::string error;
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

// Gap over speed to the nearest vehicle ahead in the same lane, for every vehicle above 5 m/s
// at the start frame (within 1.5 m laterally, heading within 0.3 rad, gap below 60 m).
std::vector<double> StartHeadways(const Scenario& sc) {
  const int f = sc.start_frame();
  std::vector<double> out;
  for (const Agent& a : sc.agents) {
    if (!a.ValidAt(f) || a.type != AgentType::kVehicle) continue;
    const AgentState& s = a.states[f];
    const double speed = std::hypot(s.vx, s.vy);
    if (speed < 5.0) continue;
    double best = 60.0;
    for (const Agent& b : sc.agents) {
      if (&b == &a || !b.ValidAt(f)) continue;
      const AgentState& t = b.states[f];
      const Vec2 d = ToLocal(Pose2{s.x, s.y, s.heading}, Vec2(t.x, t.y));
      if (d.x() <= 0.0 || std::abs(d.y()) > 1.5 || std::abs(WrapAngle(t.heading - s.heading)) > 0.3)
        continue;
      best = std::min(best, d.x() - 0.5 * (a.length + b.length));
    }
    if (best < 60.0) out.push_back(best / speed);
  }
  return out;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

TEST(DomainRandomization, CloseTrafficDrawsFromItsOwnStreamAndWithinItsRanges) {
  DomainRandomization base;
  base.lane_width_min = 3.0;
  base.lane_width_max = 4.0;
  base.position_noise_max = 0.05;
  DomainRandomization close = base;
  close.headway_min = 0.6;
  close.headway_max = 0.9;
  close.density_scale_max = 3.0;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const SceneRandomization a = DrawSceneRandomization(base, seed);
    const SceneRandomization b = DrawSceneRandomization(close, seed);
    // The earlier factors draw the same values with the new ones on.
    EXPECT_EQ(a.lane_width, b.lane_width);
    EXPECT_EQ(a.position_noise, b.position_noise);
    EXPECT_EQ(a.traffic_seed, b.traffic_seed);
    EXPECT_EQ(a.noise_seed, b.noise_seed);
    EXPECT_EQ(a.density_scale, 1.0);
    EXPECT_EQ(a.headway_max, 0.0);
    EXPECT_GE(b.expert_headway, 0.6);
    EXPECT_LE(b.expert_headway, 0.9);
    EXPECT_GE(b.density_scale, 1.0);
    EXPECT_LE(b.density_scale, 3.0);
  }
  DomainRandomization bad;
  bad.headway_min = 0.9;
  bad.headway_max = 0.6;
  EXPECT_NE(ErrorOf(bad).find("headway_min"), std::string::npos) << ErrorOf(bad);
  bad = DomainRandomization();
  bad.density_scale_max = 0.5;
  EXPECT_NE(ErrorOf(bad).find("density_scale_max"), std::string::npos) << ErrorOf(bad);
}

TEST(DomainRandomization, CloseTrafficFollowsCloserInMoreVehicles) {
  GeneratorOptions plain;
  GeneratorOptions close;
  close.randomization.headway_min = 0.6;
  close.randomization.headway_max = 0.8;
  close.randomization.density_scale_max = 3.0;
  std::vector<double> plain_headways, close_headways;
  size_t plain_agents = 0, close_agents = 0;
  for (int i = 0; i < 6; ++i) {
    const std::string id = "dense_" + std::to_string(i);
    const Scenario a = GenerateScenario(plain, "near_multiple_vehicles", id, 11).scenario;
    const Scenario b = GenerateScenario(close, "near_multiple_vehicles", id, 11).scenario;
    EXPECT_TRUE(b.HasTag("domain_randomized"));
    plain_agents += a.agents.size();
    close_agents += b.agents.size();
    for (double h : StartHeadways(a)) plain_headways.push_back(h);
    for (double h : StartHeadways(b)) close_headways.push_back(h);
  }
  EXPECT_GT(close_agents, plain_agents);
  ASSERT_GE(close_headways.size(), 10u);
  ASSERT_GE(plain_headways.size(), 10u);
  EXPECT_LT(Median(close_headways), 0.8 * Median(plain_headways))
      << Median(close_headways) << " against " << Median(plain_headways);
}

}  // namespace
}  // namespace g2dp
