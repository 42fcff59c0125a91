// Signalised-intersection scenario types: starting a left / right turn or a straight traversal,
// and standing in a queue at a red light (stationary_in_traffic).
#include <algorithm>
#include <cmath>

#include "scenarios/scenario_types_common.h"

namespace g2dp {
namespace {

enum class JunctionMode { kStoppedAtRed, kApproachingGreen, kLongRed };

// Movements from any lane of `arm` with this turn.
std::vector<const RoadLayout::Movement*> MovementsOf(const RoadLayout& layout, int arm, Turn turn) {
  std::vector<const RoadLayout::Movement*> out;
  for (const RoadLayout::Movement& m : layout.movements) {
    if (m.from_arm == arm && m.turn == turn) out.push_back(&m);
  }
  return out;
}

const RoadLayout::Movement* RandomMovementFromLane(Sampler& rng, const RoadLayout& layout,
                                                   int lane) {
  std::vector<const RoadLayout::Movement*> ms;
  for (const RoadLayout::Movement& m : layout.movements) {
    if (m.from_lane == lane) ms.push_back(&m);
  }
  return ms.empty() ? nullptr : ms[rng.Int(0, static_cast<int>(ms.size()) - 1)];
}

// Vehicles queued at (or approaching) the stop line of `lane`, or driving through on green.
void FillApproach(SceneBuilder& b, int lane, bool green, int skip_lane) {
  Sampler& rng = b.rng();
  const RoadLayout& layout = b.layout();
  if (lane == skip_lane) return;
  const double stop = layout.map.FindLane(lane)->centerline.length();
  double back = stop - 1.5;  // front of the next queued vehicle
  const int queued = green ? 0 : rng.Int(0, 3);
  for (int i = 0; i < queued; ++i) {
    const RoadLayout::Movement* m = RandomMovementFromLane(rng, layout, lane);
    if (m == nullptr) return;
    auto path = b.Path({m->from_lane, m->connector, m->to_lane});
    Actor a = b.Vehicle(path, 0.0, 0.0, rng.Bernoulli(0.05));
    a.s = back - 0.5 * a.length;
    a.idm.lane_changes = false;
    back = a.s - 0.5 * a.length - rng.Uniform(2.0, 3.5);
    b.Place(a, 0.8);
  }
  const double v = layout.speed_limit * rng.Uniform(0.6, 0.85);
  for (double s = back - rng.Uniform(25.0, 60.0); s > 20.0; s -= rng.Uniform(30.0, 70.0)) {
    const RoadLayout::Movement* m = RandomMovementFromLane(rng, layout, lane);
    if (m == nullptr) return;
    auto path = b.Path({m->from_lane, m->connector, m->to_lane});
    Actor a = b.Vehicle(path, s, v);
    a.idm.lane_changes = false;
    b.Place(a, 1.0);
  }
}

void BuildJunction(SceneBuilder& b, Turn turn, JunctionMode mode) {
  Sampler& rng = b.rng();
  IntersectionOptions o;
  o.arms = rng.Bernoulli(0.35) ? 3 : 4;
  o.lanes_in.assign(4, 1);
  o.lanes_out.assign(4, 1);
  for (int a = 0; a < 4; ++a) {
    o.lanes_in[a] = rng.Int(1, o.arms == 3 ? 2 : 3);
    o.lanes_out[a] = rng.Int(1, 2);
  }
  o.speed_limit = b.SpeedLimit(30, 60);
  o.rotation = rng.Uniform(-kPi, kPi);
  if (b.lane_width() > 0.0) o.lane_width = b.lane_width();
  SignalPlan plan;
  for (int a = 0; a < o.arms; ++a) plan.green.push_back(rng.Uniform(9.0, 15.0));
  // A layout without signals first, to know which arms allow the turn.
  RoadLayout probe = BuildIntersection(o, plan);
  std::vector<int> arms;
  for (int a = 0; a < o.arms; ++a) {
    if (!MovementsOf(probe, a, turn).empty()) arms.push_back(a);
  }
  const int ego_arm = arms[rng.Int(0, static_cast<int>(arms.size()) - 1)];
  plan.green[ego_arm] = std::max(plan.green[ego_arm], 12.0);
  double t_green = 0.0;
  switch (mode) {
    case JunctionMode::kStoppedAtRed:
      t_green = rng.Uniform(0.5, 4.0);
      break;
    case JunctionMode::kApproachingGreen:
      t_green = -rng.Uniform(0.5, 3.0);
      break;
    case JunctionMode::kLongRed:
      t_green = rng.Uniform(9.0, 13.0);
      plan.green[ego_arm] = std::max(plan.green[ego_arm], 10.0);
      break;
  }
  double phase_start = 0.0;
  for (int a = 0; a < ego_arm; ++a) phase_start += plan.green[a] + plan.yellow + plan.all_red;
  plan.offset = phase_start - t_green;
  b.SetLayout(BuildIntersection(o, plan));
  const RoadLayout& layout = b.layout();
  const std::vector<const RoadLayout::Movement*> choices = MovementsOf(layout, ego_arm, turn);
  const RoadLayout::Movement* m = choices[rng.Int(0, static_cast<int>(choices.size()) - 1)];
  auto ego_path = b.Path({m->from_lane, m->connector, m->to_lane});
  const double stop = layout.map.FindLane(m->from_lane)->centerline.length();
  const double front = 4.049;
  // Queue ahead of the ego, then the ego.
  double back = stop - rng.Uniform(1.0, 2.5);
  const int queue = mode == JunctionMode::kLongRed        ? rng.Int(2, 4)
                    : mode == JunctionMode::kStoppedAtRed ? rng.Int(0, 2)
                                                          : 0;
  std::vector<Actor> queued;
  for (int i = 0; i < queue; ++i) {
    const RoadLayout::Movement* qm = RandomMovementFromLane(rng, layout, m->from_lane);
    if (qm == nullptr) break;
    Actor a = b.Vehicle(b.Path({qm->from_lane, qm->connector, qm->to_lane}), 0.0, 0.0,
                        rng.Bernoulli(0.05));
    a.s = back - 0.5 * a.length;
    a.idm.lane_changes = false;
    back = a.s - 0.5 * a.length - rng.Uniform(2.0, 3.5);
    queued.push_back(a);
  }
  if (mode == JunctionMode::kApproachingGreen) {
    const double v = layout.speed_limit * rng.Uniform(0.5, 0.7);
    b.SetEgo(ego_path, stop - rng.Uniform(20.0, 40.0) - front - 2.0 * v, v);
  } else {
    b.SetEgo(ego_path, back - front - rng.Uniform(0.5, 1.5), 0.0);
  }
  for (Actor& a : queued) b.Place(a, 0.5);
  for (int a = 0; a < o.arms; ++a) {
    const bool green = layout.signals.StateOf(a, -2.0) == TrafficLightState::kGreen;
    for (int lane : layout.arms[a].incoming) FillApproach(b, lane, green, m->from_lane);
    for (int lane : layout.arms[a].outgoing) {
      auto path = b.Path({lane});
      if (rng.Bernoulli(0.5)) b.FillLane(path, 15.0, path->length(), layout.speed_limit * 0.8, 1.5);
    }
  }
  // Behind the ego in its lane.
  if (rng.Bernoulli(0.6)) {
    Actor a = b.Vehicle(ego_path, 0.0, b.ego().v);
    a.s = b.ego().s - b.ego().rear - rng.Uniform(4.0, 10.0) - 0.5 * a.length;
    a.idm.lane_changes = false;
    if (a.s > 5.0) b.Place(a, 1.0);
  }
  for (const Crossing& c : layout.crossings) {
    if (rng.Bernoulli(0.3))
      b.AddPedestrian(b.Crosser(c, rng.Bernoulli(0.5), rng.Uniform(-2.0, 10.0)));
  }
  b.AddWalkers(rng.Int(1, 4));
  b.facts().connector_id = m->connector;
  b.facts().turn = turn;
}

bool CheckStarting(const Scenario& sc, const ScenarioFacts& f, std::string* why) {
  if (std::count(sc.route.lane_ids.begin(), sc.route.lane_ids.end(), f.connector_id) == 0) {
    return Fail(why, "the route misses the turn's connector");
  }
  const Lane* conn = sc.map.FindLane(f.connector_id);
  const int out_lane = conn->successors.empty() ? -1 : conn->successors.front();
  int entered = -1;
  bool exited = false;
  for (int k = 0; k < sc.num_frames; ++k) {
    const std::vector<int> in = sc.map.LanesContaining(EgoBoxAt(sc, k).center);
    if (entered < 0 && std::count(in.begin(), in.end(), f.connector_id)) entered = k;
    if (entered >= 0 && std::count(in.begin(), in.end(), out_lane)) exited = true;
  }
  if (entered < sc.start_frame())
    return Fail(why, "the ego does not enter the intersection after the start");
  if (!exited) return Fail(why, "the ego does not complete the turn");
  const double dh =
      WrapAngle(sc.expert_log.back().pose.heading - sc.expert_log[sc.start_frame()].pose.heading);
  if (f.turn == Turn::kLeft && dh < 0.9) return Fail(why, "no left turn");
  if (f.turn == Turn::kRight && dh > -0.9) return Fail(why, "no right turn");
  if (f.turn == Turn::kStraight && std::abs(dh) > 0.5) return Fail(why, "not straight");
  return true;
}

bool CheckStationary(const Scenario& sc, const ScenarioFacts&, std::string* why) {
  int still = 0, crowded = 0;
  for (int k = sc.start_frame(); k < sc.num_frames; ++k) {
    if (EgoSpeed(sc, k) >= 0.3) continue;
    ++still;
    const Vec2 c = EgoBoxAt(sc, k).center;
    int near = 0;
    for (const Agent& a : sc.agents) {
      if (a.type == AgentType::kVehicle && a.ValidAt(k) &&
          (a.states[k].position() - c).norm() < 25.0)
        ++near;
    }
    if (near >= 3) ++crowded;
  }
  if (still < 60) return Fail(why, "stationary on " + std::to_string(still) + " frames");
  if (crowded < 10) return Fail(why, "too few vehicles around while stationary");
  return true;
}

void BuildLeft(SceneBuilder& b) {
  BuildJunction(
      b, Turn::kLeft,
      b.rng().Bernoulli(0.65) ? JunctionMode::kStoppedAtRed : JunctionMode::kApproachingGreen);
}
void BuildRight(SceneBuilder& b) {
  BuildJunction(
      b, Turn::kRight,
      b.rng().Bernoulli(0.65) ? JunctionMode::kStoppedAtRed : JunctionMode::kApproachingGreen);
}
void BuildStraight(SceneBuilder& b) {
  BuildJunction(
      b, Turn::kStraight,
      b.rng().Bernoulli(0.75) ? JunctionMode::kStoppedAtRed : JunctionMode::kApproachingGreen);
}
void BuildStationary(SceneBuilder& b) {
  const Turn turns[] = {Turn::kStraight, Turn::kLeft, Turn::kRight};
  BuildJunction(b, turns[b.rng().Int(0, 2)], JunctionMode::kLongRed);
}

}  // namespace

void RegisterIntersectionScenarioTypes(ScenarioTypeRegistry& r) {
  RegisterType(r, "starting_left_turn", "nuplan",
               "the ego starts a left turn at a signalised intersection", BuildLeft, CheckStarting);
  RegisterType(r, "starting_right_turn", "nuplan",
               "the ego starts a right turn at a signalised intersection", BuildRight,
               CheckStarting);
  RegisterType(r, "starting_straight_traffic_light_intersection_traversal", "nuplan",
               "the ego crosses a signalised intersection straight", BuildStraight, CheckStarting);
  RegisterType(r, "stationary_in_traffic", "nuplan", "the ego waits in a queue at a long red light",
               BuildStationary, CheckStationary);
}

}  // namespace g2dp
