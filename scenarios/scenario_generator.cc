// Scenario generation with acceptance checks and retries (see scenario_generator.h).
#include "scenarios/scenario_generator.h"

#include <algorithm>
#include <cmath>

#include "core/rng.h"
#include "scenarios/expert_driver.h"
#include "scenarios/scenario_checks.h"
#include "scenarios/scenario_types.h"
#include "scenarios/validation.h"

namespace g2dp {
namespace {

std::vector<EgoState> ExpertLog(const Actor& ego, const VehicleParameters& vp, double dt,
                                int history_frames) {
  const int n = static_cast<int>(ego.log.size());
  std::vector<double> v(n), h(n);
  for (int k = 0; k < n; ++k) {
    v[k] = std::hypot(ego.log[k].vx, ego.log[k].vy);
    h[k] = ego.log[k].heading;
  }
  auto diff = [&](const std::vector<double>& x, int k, bool angle) {
    const int a = std::max(0, k - 1);
    const int b = std::min(n - 1, k + 1);
    const double dx = angle ? WrapAngle(x[b] - x[a]) : x[b] - x[a];
    return dx / ((b - a) * dt);
  };
  std::vector<double> yaw_rate(n), steer(n);
  for (int k = 0; k < n; ++k) {
    yaw_rate[k] = diff(h, k, true);
    steer[k] = std::atan(vp.wheel_base * yaw_rate[k] / std::max(v[k], 0.5));
  }
  std::vector<EgoState> log(n);
  for (int k = 0; k < n; ++k) {
    EgoState& e = log[k];
    e.time = (k - history_frames) * dt;
    e.pose = {ego.log[k].x, ego.log[k].y, ego.log[k].heading};
    e.vx = v[k];
    e.vy = 0.0;
    e.ax = diff(v, k, false);
    e.yaw_rate = yaw_rate[k];
    e.ay = v[k] * yaw_rate[k];
    e.yaw_acceleration = diff(yaw_rate, k, false);
    e.steering_angle = steer[k];
    e.steering_rate = diff(steer, k, false);
  }
  return log;
}

bool Adjacent(const Map& map, int a, int b) {
  const Lane* la = map.FindLane(a);
  if (!la) return false;
  return std::count(la->successors.begin(), la->successors.end(), b) > 0 ||
         la->left_neighbor == b || la->right_neighbor == b;
}

// The lanes the expert drove, in order, made connected, then continued along its final path.
std::vector<int> RouteOf(const Actor& ego, const Map& map) {
  std::vector<int> route;
  for (int id : ego.lane_log) {
    if (id < 0 || (!route.empty() && route.back() == id)) continue;
    if (!route.empty() && !Adjacent(map, route.back(), id)) {
      // A lane change across a section boundary: insert the lane that links the two.
      const Lane* prev = map.FindLane(route.back());
      int link = -1;
      for (int succ : prev->successors) {
        if (Adjacent(map, succ, id)) link = succ;
      }
      for (int nb : {prev->left_neighbor, prev->right_neighbor}) {
        if (link < 0 && nb >= 0 && Adjacent(map, nb, id)) link = nb;
      }
      if (link >= 0 && std::count(route.begin(), route.end(), link) == 0) route.push_back(link);
    }
    if (std::count(route.begin(), route.end(), id) == 0) route.push_back(id);
  }
  bool after = false;
  for (int id : ego.path->lane_ids()) {
    if (after && std::count(route.begin(), route.end(), id) == 0) route.push_back(id);
    if (!route.empty() && id == route.back()) after = true;
  }
  return route;
}

}  // namespace

bool GeneratorOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (duration < 1.0 || duration > 60.0) return fail("duration must be in [1, 60] s");
  if (history_frames < 0 || history_frames > 100) return fail("history_frames must be in [0, 100]");
  if (dt <= 0.0 || dt > 0.5) return fail("dt must be in (0, 0.5]");
  if (imperfect_expert_share < 0.0 || imperfect_expert_share > 1.0) {
    return fail("imperfect_expert_share must be in [0, 1]");
  }
  if (imperfect_agent_share < 0.0 || imperfect_agent_share > 1.0) {
    return fail("imperfect_agent_share must be in [0, 1]");
  }
  if (difficulty < 0.0 || difficulty > 1.0) return fail("difficulty must be in [0, 1]");
  if (max_attempts < 1) return fail("max_attempts must be >= 1");
  return randomization.IsValid(error);
}

int GeneratorOptions::num_frames() const {
  return history_frames + static_cast<int>(std::lround(duration / dt)) + 1;
}

GeneratedScenario SimulateScenario(const GeneratorOptions& options, const std::string& type,
                                   const std::string& id, std::uint64_t attempt_seed) {
  const std::unique_ptr<ScenarioType> spec = BuiltinScenarioTypes().Create(type);
  Sampler rng(attempt_seed);
  const bool imperfect = rng.Bernoulli(options.imperfect_expert_share);
  const SceneRandomization randomized = DrawSceneRandomization(options.randomization, attempt_seed);
  SceneOptions scene_options;
  scene_options.difficulty = options.difficulty;
  scene_options.imperfect_agent_share = options.imperfect_agent_share;
  scene_options.lane_width = randomized.lane_width;
  if (randomized.headway_max > 0.0) {
    scene_options.headway_min = randomized.headway_min;
    scene_options.headway_max = randomized.headway_max;
  }
  scene_options.density_scale = randomized.density_scale;
  SceneBuilder builder(rng, scene_options, imperfect);
  if (randomized.expert_headway > 0.0 && !builder.style().imperfect) {
    builder.style().time_headway = randomized.expert_headway;
  }
  spec->build(builder);
  ThinTraffic(&builder.vehicles(), builder.facts(), randomized.vehicle_keep,
              randomized.traffic_seed);
  std::unique_ptr<RoadLayout> layout = builder.TakeLayout();
  const int frames = options.num_frames();
  layout->FillLightStates(frames, options.history_frames, options.dt);
  layout->map.BuildIndex();

  TrafficSim sim(*layout, frames, options.history_frames, options.dt);
  for (Actor& a : builder.vehicles()) sim.AddVehicle(std::move(a));
  for (Pedestrian& p : builder.pedestrians()) sim.AddPedestrian(std::move(p));
  ExpertDriver driver(builder.style(), builder.plan());
  Actor ego = driver.MakeEgo(0, layout->speed_limit);
  ego.path = builder.ego().path;
  ego.s = builder.ego().s;
  ego.v = builder.ego().v;
  sim.SetEgo(std::move(ego), [&driver](TrafficSim& s, Actor& e, int frame, double t) {
    return driver.Step(s, e, frame, t);
  });
  sim.Run();

  GeneratedScenario out;
  out.facts = builder.facts();
  Scenario& sc = out.scenario;
  sc.id = id;
  sc.type = type;
  sc.tags.push_back("generated");
  if (options.difficulty > 0.0) sc.tags.push_back("hard_pool");
  if (builder.style().imperfect) sc.tags.push_back("imperfect_expert");
  if (options.randomization.enabled()) sc.tags.push_back("domain_randomized");
  for (const std::string& tag : out.facts.tags) sc.tags.push_back(tag);
  sc.seed = attempt_seed;
  sc.dt = options.dt;
  sc.history_frames = options.history_frames;
  sc.num_frames = frames;
  sc.map = layout->map;
  if (randomized.map_spacing > 0.0) {
    CoarsenLanes(&sc.map, randomized.map_tolerance, randomized.map_spacing);
  }
  sc.map.BuildIndex();
  for (const Actor& a : sim.vehicles()) {
    if (a.ego) continue;
    Agent agent;
    agent.id = a.id;
    agent.type = a.type;
    agent.length = a.length;
    agent.width = a.width;
    agent.states = a.log;
    if (std::none_of(agent.states.begin(), agent.states.end(),
                     [](const AgentState& s) { return s.valid; })) {
      continue;
    }
    sc.agents.push_back(std::move(agent));
  }
  for (const Pedestrian& p : sim.pedestrians()) {
    Agent agent;
    agent.id = p.id;
    agent.type = AgentType::kPedestrian;
    agent.length = p.length;
    agent.width = p.width;
    agent.states = p.log;
    sc.agents.push_back(std::move(agent));
  }
  AddTrackingNoise(&sc.agents, randomized.position_noise, randomized.noise_seed);
  const Actor& ego_actor = sim.vehicles()[sim.ego_index()];
  sc.expert_log = ExpertLog(ego_actor, sc.ego_vehicle, options.dt, options.history_frames);
  sc.ego_initial = sc.expert_log[sc.start_frame()];
  sc.route.lane_ids = RouteOf(ego_actor, sc.map);
  sc.route.goal = sc.expert_log.back().pose;
  return out;
}

std::vector<std::string> AcceptanceProblems(const GeneratedScenario& g) {
  const Scenario& sc = g.scenario;
  std::vector<std::string> problems = ValidateScenario(sc);
  const bool imperfect = sc.HasTag("imperfect_expert");
  CheckOptions check;
  check.ego_may_collide = imperfect;
  for (const std::string& p : CheckGeneratedScenario(sc, check)) problems.push_back(p);
  if (!imperfect) {
    const std::string comfort = ComfortViolation(ExpertComfortSeries(sc));
    if (!comfort.empty()) problems.push_back("expert not comfortable: " + comfort);
  }
  const std::unique_ptr<ScenarioType> spec = BuiltinScenarioTypes().Create(sc.type);
  std::string why;
  if (!spec->check(sc, g.facts, &why)) problems.push_back("situation missing: " + why);
  return problems;
}

GeneratedScenario GenerateScenario(const GeneratorOptions& options, const std::string& type,
                                   const std::string& id, std::uint64_t seed) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("generator options: " + error);
  std::vector<std::string> rejected;
  for (int attempt = 0; attempt < options.max_attempts; ++attempt) {
    GeneratedScenario g = SimulateScenario(options, type, id, DeriveSeed(seed, id, attempt));
    const std::vector<std::string> problems = AcceptanceProblems(g);
    if (problems.empty()) {
      g.attempts = attempt + 1;
      g.rejected = rejected;
      return g;
    }
    rejected.push_back(problems.front());
  }
  std::string message = "scenario " + id + " (" + type + "): no acceptable draw in " +
                        std::to_string(options.max_attempts) + " attempts; last reasons:";
  for (size_t i = rejected.size() > 3 ? rejected.size() - 3 : 0; i < rejected.size(); ++i) {
    message += " [" + rejected[i] + "]";
  }
  throw GenerationError(message);
}

}  // namespace g2dp
