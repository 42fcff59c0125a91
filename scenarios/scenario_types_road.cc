// Road scenario types: following / stopping with a lead, behind a long vehicle, high and low
// speed, high lateral acceleration, pick-up / drop-off, waiting for a pedestrian, changing lane,
// near multiple vehicles.
#include <algorithm>
#include <cmath>

#include "scenarios/scenario_types_common.h"

namespace g2dp {
namespace {

// A road with `lf` forward lanes and typical urban / rural traffic.
RoadScene BasicRoad(SceneBuilder& b, int lf_lo, int lf_hi, int kmh_lo, int kmh_hi) {
  Sampler& rng = b.rng();
  RoadScene s;
  s.road.lanes_forward = rng.Int(lf_lo, lf_hi);
  s.road.lanes_backward = rng.Int(s.road.lanes_forward == 1 ? 1 : 0, 2);
  s.road.speed_limit = b.SpeedLimit(kmh_lo, kmh_hi);
  s.road.length = RoadLengthFor(s.road.speed_limit, s.ego_s);
  s.road.curves = GentleCurves(rng, s.road.length, 0.4, 250.0);
  s.road.crosswalks = {};
  s.ego_lane = rng.Int(0, s.road.lanes_forward - 1);
  s.ego_speed = s.road.speed_limit * rng.Uniform(0.6, 0.85);
  s.density = rng.Uniform(1.2, 3.0);
  s.walkers = rng.Int(0, 4);
  return s;
}

Actor& Last(SceneBuilder& b) { return b.vehicles().back(); }

constexpr double kLaneDropShare = 0.35;  // changing_lane scenarios whose change a lane drop forces

void BuildFollowing(SceneBuilder& b) {
  Sampler& rng = b.rng();
  RoadScene s = BasicRoad(b, 1, 3, 40, 80);
  s.reserve_ahead = 100.0;
  auto path = BuildRoadScene(b, s);
  const double gap = rng.Uniform(10.0, 30.0) * (1.0 - 0.4 * b.difficulty());
  const int id = AddLead(b, path, gap, s.ego_speed * rng.Uniform(0.85, 1.0), rng.Bernoulli(0.05));
  if (id >= 0) {
    Last(b).idm.desired_speed = s.road.speed_limit * rng.Uniform(0.55, 0.8);
    if (b.difficulty() > 0.0 && rng.Bernoulli(0.5)) {
      Last(b).slow_time = rng.Uniform(3.0, 8.0);
      Last(b).slow_speed = Last(b).idm.desired_speed * 0.6;
    }
  }
  b.facts().lead_id = id;
  if (b.difficulty() > 0.0 && s.road.lanes_forward > 1 && rng.Bernoulli(0.4)) {
    AddCutIn(b, s.ego_lane == 0 ? 1 : -1, rng.Uniform(3.0, 8.0));
  }
}

bool CheckFollowing(const Scenario& sc, const ScenarioFacts& f, std::string* why) {
  const Agent* lead = AgentById(sc, f.lead_id);
  if (!lead) return Fail(why, "no lead");
  const EgoPathFrame path(sc);
  const int n = FramesAhead(sc, path, *lead, 45.0, 1.8, 3.0);
  if (n < 50) return Fail(why, "lead ahead while moving on only " + std::to_string(n) + " frames");
  return true;
}

void BuildStopping(SceneBuilder& b) {
  Sampler& rng = b.rng();
  RoadScene s = BasicRoad(b, 1, 2, 30, 60);
  s.reserve_ahead = 90.0;
  auto path = BuildRoadScene(b, s);
  const int id =
      AddLead(b, path, rng.Uniform(8.0, 25.0), s.ego_speed * rng.Uniform(0.9, 1.0), false);
  if (id >= 0) {
    Last(b).stop_time = rng.Uniform(1.0, 6.0);
    Last(b).stop_decel = rng.Uniform(1.5, 3.0) + 1.2 * b.difficulty();
  }
  b.facts().lead_id = id;
}

bool CheckStopping(const Scenario& sc, const ScenarioFacts& f, std::string* why) {
  const Agent* lead = AgentById(sc, f.lead_id);
  if (!lead) return Fail(why, "no lead");
  const EgoPathFrame path(sc);
  int lead_stop = -1;
  for (int k = sc.start_frame(); k < sc.num_frames; ++k) {
    if (lead->ValidAt(k) && lead->states[k].speed() < 0.2 && path.GapAhead(*lead, k, 1.8) > -2.0) {
      lead_stop = k;
      break;
    }
  }
  if (lead_stop < 0) return Fail(why, "the lead never stops ahead of the ego");
  if (lead->states[sc.start_frame()].speed() < 1.0 && EgoSpeed(sc, sc.start_frame()) < 1.0) {
    return Fail(why, "lead and ego already stopped at the start");
  }
  for (int k = lead_stop; k < sc.num_frames; ++k) {
    const double gap = path.GapAhead(*lead, k, 1.8);
    if (EgoSpeed(sc, k) < 0.3 && gap > -2.0 && gap < 20.0) return true;
  }
  return Fail(why, "the ego does not stop behind the stopped lead");
}

void BuildLongVehicle(SceneBuilder& b) {
  Sampler& rng = b.rng();
  RoadScene s = BasicRoad(b, 1, 3, 40, 80);
  s.reserve_ahead = 100.0;
  auto path = BuildRoadScene(b, s);
  const int id =
      AddLead(b, path, rng.Uniform(6.0, 20.0), s.ego_speed * rng.Uniform(0.9, 1.0), true);
  if (id >= 0) Last(b).idm.desired_speed = s.road.speed_limit * rng.Uniform(0.65, 0.85);
  b.facts().lead_id = id;
}

bool CheckLongVehicle(const Scenario& sc, const ScenarioFacts& f, std::string* why) {
  const Agent* lead = AgentById(sc, f.lead_id);
  if (!lead || lead->length < 8.5) return Fail(why, "no long lead vehicle");
  const EgoPathFrame path(sc);
  const int n = FramesAhead(sc, path, *lead, 30.0, 2.0, 0.0);
  if (n < 30) return Fail(why, "long vehicle ahead on only " + std::to_string(n) + " frames");
  return true;
}

void BuildHighSpeed(SceneBuilder& b) {
  Sampler& rng = b.rng();
  RoadScene s;
  s.road.lanes_forward = rng.Int(2, 4);
  s.road.lanes_backward = rng.Int(0, 3);
  s.road.speed_limit = b.SpeedLimit(90, 110);
  s.road.section_length = 120.0;
  s.road.length = RoadLengthFor(s.road.speed_limit, s.ego_s);
  s.road.curves = GentleCurves(rng, s.road.length, 0.5, 1200.0);
  s.road.walkways = false;
  s.road.shoulder = rng.Bernoulli(0.5);
  s.ego_lane = rng.Int(0, s.road.lanes_forward - 1);
  s.ego_speed = s.road.speed_limit * rng.Uniform(0.85, 0.95);
  s.density = rng.Uniform(0.5, 1.3);
  s.reserve_ahead = 400.0;
  s.walkers = 0;
  b.style().speed_factor = std::max(b.style().speed_factor, rng.Uniform(0.93, 1.0));
  BuildRoadScene(b, s);
}

bool CheckHighSpeed(const Scenario& sc, const ScenarioFacts&, std::string* why) {
  double vmax = 0.0;
  for (int k = sc.start_frame(); k < sc.num_frames; ++k) vmax = std::max(vmax, EgoSpeed(sc, k));
  if (vmax < 20.0) return Fail(why, "max speed " + std::to_string(vmax) + " m/s < 20");
  return true;
}

void BuildLowSpeed(SceneBuilder& b) {
  Sampler& rng = b.rng();
  RoadScene s = BasicRoad(b, 1, 1, 30, 50);
  s.ego_speed = rng.Uniform(0.8, 2.5);
  s.reserve_ahead = 1e4;
  s.cyclists = false;
  auto path = BuildRoadScene(b, s);
  // A creeping queue ahead: the head vehicle moves at walking pace with stop-and-go.
  const int n = rng.Int(2, 5);
  double gap = rng.Uniform(3.0, 6.0);
  int first = -1;
  for (int i = 0; i < n; ++i) {
    const int id = AddLead(b, path, gap, s.ego_speed, rng.Bernoulli(0.1));
    if (id < 0) break;
    if (first < 0) first = id;
    Actor& a = Last(b);
    gap = a.s + 0.5 * a.length - (b.ego().s + b.ego().front) + rng.Uniform(2.5, 5.0);
    if (i == n - 1) {
      a.idm.desired_speed = rng.Uniform(1.0, 2.5);
      a.stop_time = rng.Uniform(2.0, 7.0);
      a.resume_time = a.stop_time + rng.Uniform(1.5, 4.0);
      a.stop_decel = 1.0;
    }
  }
  b.facts().lead_id = first;
}

bool CheckLowSpeed(const Scenario& sc, const ScenarioFacts&, std::string* why) {
  double sum = 0.0, vmax = 0.0;
  int moving = 0, n = 0;
  for (int k = sc.start_frame(); k < sc.num_frames; ++k, ++n) {
    const double v = EgoSpeed(sc, k);
    sum += v;
    vmax = std::max(vmax, v);
    if (v > 0.3) ++moving;
  }
  const double mean = sum / std::max(1, n);
  if (mean < 0.2 || mean > 4.0 || vmax > 7.0)
    return Fail(why, "mean speed " + std::to_string(mean));
  if (moving < 30) return Fail(why, "the ego barely moves");
  return true;
}

void BuildLateral(SceneBuilder& b) {
  Sampler& rng = b.rng();
  RoadScene s;
  const double radius = rng.Uniform(45.0, 130.0);
  b.style().curve_lat_accel = rng.Uniform(2.2, 2.9);
  b.style().max_yaw_rate = 0.75;
  b.style().speed_factor = 1.0;
  const double vc = std::sqrt(b.style().curve_lat_accel * radius);
  const int kmh = std::clamp(static_cast<int>(std::ceil(vc * 1.12 * 3.6 / 10.0)) * 10, 40, 110);
  s.road.speed_limit = kmh / 3.6;
  s.road.lanes_forward = rng.Int(1, 2);
  s.road.lanes_backward = rng.Int(0, 1) + (s.road.lanes_forward == 1 ? 1 : 0);
  s.road.length = RoadLengthFor(s.road.speed_limit, s.ego_s);
  RoadCurve c;
  c.s_begin = s.ego_s + rng.Uniform(40.0, 80.0);
  c.length = rng.Uniform(50.0, 120.0);
  c.transition = rng.Uniform(15.0, 30.0);
  c.curvature = (rng.Bernoulli(0.5) ? 1.0 : -1.0) / radius;
  s.road.curves = {c};
  s.ego_lane = rng.Int(0, s.road.lanes_forward - 1);
  s.ego_speed = std::min(s.road.speed_limit * 0.95, vc * rng.Uniform(0.95, 1.1));
  s.density = rng.Uniform(0.5, 1.5);
  s.reserve_ahead = 150.0;
  s.cyclists = false;
  BuildRoadScene(b, s);
}

bool CheckLateral(const Scenario& sc, const ScenarioFacts&, std::string* why) {
  double best = 0.0;
  for (int k = sc.start_frame(); k < sc.num_frames; ++k)
    best = std::max(best, std::abs(sc.expert_log[k].ay));
  if (best < 1.6) return Fail(why, "max lateral acceleration " + std::to_string(best));
  return true;
}

void BuildPickupDropoff(SceneBuilder& b) {
  Sampler& rng = b.rng();
  RoadScene s = BasicRoad(b, 1, 2, 30, 50);
  s.road.lanes_backward = 1;
  s.road.pudo_begin = s.ego_s + rng.Uniform(40.0, 80.0);
  s.road.pudo_length = rng.Uniform(40.0, 60.0);
  s.ego_lane = s.road.lanes_forward - 1;
  s.reserve_ahead = rng.Uniform(30.0, 60.0);
  s.walkers = rng.Int(2, 5);
  s.cyclists = false;
  BuildRoadScene(b, s);
  RoadLayout& layout = b.layout();
  const double wf = s.road.lanes_forward * layout.lane_width;
  const int n = rng.Int(1, 3);
  double at = s.road.pudo_begin + rng.Uniform(10.0, 14.0);
  for (int i = 0; i < n && at < s.road.pudo_begin + s.road.pudo_length - 8.0; ++i) {
    const double len = rng.Uniform(4.3, 5.2);
    const Vec2 p = layout.RoadPoint(at, -(wf + 1.45));
    Actor car = b.Parked({p.x(), p.y(), layout.RoadHeading(at)}, len, rng.Uniform(1.8, 2.0),
                         AgentType::kVehicle);
    const int id = car.id;
    if (b.Place(car, 0.3)) b.facts().bay_vehicle_ids.push_back(id);
    at += len + rng.Uniform(2.0, 6.0);
  }
}

bool CheckPickupDropoff(const Scenario& sc, const ScenarioFacts& f, std::string* why) {
  if (sc.map.pickup_zones.empty() || f.bay_vehicle_ids.empty())
    return Fail(why, "no pick-up / drop-off zone in the map or no stopped vehicle");
  int inside = 0;
  for (int k = sc.start_frame(); k < sc.num_frames; ++k) {
    const Vec2 c = EgoBoxAt(sc, k).center;
    for (const PickupZone& z : sc.map.pickup_zones) inside += Contains(z.polygon, c) ? 1 : 0;
  }
  if (inside < 10)
    return Fail(
        why, "the ego is in the pick-up / drop-off zone on " + std::to_string(inside) + " frames");
  return true;
}

void BuildWaitingPedestrian(SceneBuilder& b) {
  Sampler& rng = b.rng();
  RoadScene s = BasicRoad(b, 1, 2, 30, 50);
  const double d0 = rng.Uniform(55.0, 80.0);
  s.road.crosswalks = {s.ego_s + d0};
  s.ego_speed = rng.Uniform(5.0, 8.0);
  b.plan().speed_override = s.ego_speed;
  s.reserve_ahead = d0 + 40.0;
  s.cyclists = false;
  BuildRoadScene(b, s);
  const RoadLayout& layout = b.layout();
  if (layout.crossings.empty()) return;
  const Crossing& crossing = layout.crossings[0];
  b.RemoveApproaching(0.5 * (crossing.from + crossing.to), 220.0);
  Pedestrian p = b.Crosser(crossing, rng.Bernoulli(0.25), rng.Uniform(-2.0, 0.5));
  p.ego_decel = b.style().comfort_decel + 0.8 * b.difficulty();
  p.other_decel = 4.0;
  // Step out once the ego is close enough that it has to stop and wait, but can stop comfortably.
  const double v = s.ego_speed;
  p.trigger_ego_distance =
      v * v / (2.0 * p.ego_decel) + v + rng.Uniform(6.0, 12.0) - 3.0 * b.difficulty();
  b.facts().pedestrian_id = p.id;
  b.AddPedestrian(p);
  if (rng.Bernoulli(0.4))
    b.AddPedestrian(b.Crosser(layout.crossings[0], rng.Bernoulli(0.5), rng.Uniform(0.0, 6.0)));
}

bool CheckWaitingPedestrian(const Scenario& sc, const ScenarioFacts& f, std::string* why) {
  const Agent* ped = AgentById(sc, f.pedestrian_id);
  if (!ped) return Fail(why, "no pedestrian");
  const EgoPathFrame path(sc);
  int waiting = 0;
  for (int k = sc.start_frame(); k < sc.num_frames; ++k) {
    // On the road in front of the ego (either side of its lane), walking, while the ego waits.
    const double gap = path.GapAhead(*ped, k, 9.0);
    if (gap > -1.0 && gap < 25.0 && ped->states[k].speed() > 0.3 && EgoSpeed(sc, k) < 1.5)
      ++waiting;
  }
  if (waiting < 5)
    return Fail(why, "the ego waits for the pedestrian on " + std::to_string(waiting) + " frames");
  return true;
}

// Where a lane drop must end so that the expert, which starts its forced lane change when the end
// is within kForcedChangeRange of its front, starts it 0.5-3 s after the history: the end lies at
// ego_s + front + v (history + 0.5..3 s) + range.
constexpr double kForcedChangeRange = 250.0;  // ExpertDriver::MaybeChangeLane's look-ahead

// The ego in the outer forward lane, which ends in a taper ahead (a lane drop): the change to the
// left is forced, and traffic in the dropped lane merges too (MOBIL, forced before the end).
void MakeLaneDrop(Sampler& rng, double history_s, RoadScene& s) {
  s.ego_lane = s.road.lanes_forward - 1;
  const double v = s.ego_speed;
  const double end = s.ego_s + 4.0 + v * (history_s + rng.Uniform(0.5, 3.0)) + kForcedChangeRange;
  // Four sections, the outer lane tapering over the end of the fourth.
  s.road.lane_drop_section = 3;
  s.road.section_length = end / 4.0;
  s.road.length = std::max(s.road.length, end + 120.0);
  s.cyclists = false;  // a cyclist on the outer lane would have nowhere to go
}

void BuildChangingLane(SceneBuilder& b) {
  Sampler& rng = b.rng();
  RoadScene s = BasicRoad(b, 2, 4, 40, 90);
  const bool lane_drop = rng.Bernoulli(kLaneDropShare);
  if (lane_drop) MakeLaneDrop(rng, 2.0, s);
  int dir = rng.Bernoulli(0.5) ? 1 : -1;
  if (s.ego_lane == 0) dir = -1;
  if (s.ego_lane == s.road.lanes_forward - 1) dir = 1;
  const auto ego_path = BuildRoadScene(b, s);
  RoadLayout& layout = b.layout();
  auto& vs = b.vehicles();
  if (lane_drop) {
    b.facts().dropped_lane_id = layout.dead_end_lanes.front();
    b.facts().tags.push_back("lane_drop");
    // Nobody starts in the taper or just before it (they could not merge in time).
    const double taper_zone = ego_path->length() - 80.0;
    vs.erase(std::remove_if(vs.begin(), vs.end(),
                            [&](const Actor& a) { return a.path == ego_path && a.s > taper_zone; }),
             vs.end());
  }
  const int target = layout.forward[0][s.ego_lane - dir];
  // Leave a gap in the target lane around the ego.
  const double ego_c = s.ego_s + 1.46;
  const double clear = 1.0 - 0.5 * b.difficulty();
  vs.erase(std::remove_if(vs.begin(), vs.end(),
                          [&](const Actor& a) {
                            return a.path->lane_ids().front() == target &&
                                   a.s > ego_c - 30.0 * clear && a.s < ego_c + 35.0 * clear;
                          }),
           vs.end());
  if (!lane_drop) {  // a lane drop forces the change; no plan needed
    b.plan().lane_change_direction = dir;
    b.plan().lane_change_time = rng.Uniform(0.3, 3.0);
  }
  b.facts().lane_change_direction = dir;
}

// True when following successors from `lane` reaches `target` (within a few lanes).
bool LeadsTo(const Map& map, int lane, int target) {
  for (int hops = 0; hops < 8 && lane >= 0; ++hops) {
    if (lane == target) return true;
    const Lane* l = map.FindLane(lane);
    lane = l && !l->successors.empty() ? l->successors.front() : -1;
  }
  return false;
}

bool CheckChangingLane(const Scenario& sc, const ScenarioFacts& f, std::string* why) {
  const std::vector<int>& route = sc.route.lane_ids;
  const std::vector<int> at_start = sc.map.LanesContaining(EgoBoxAt(sc, sc.start_frame()).center);
  if (f.dropped_lane_id >= 0 && std::none_of(at_start.begin(), at_start.end(), [&](int lane) {
        return LeadsTo(sc.map, lane, f.dropped_lane_id);
      })) {
    return Fail(why, "lane drop: the ego does not start in the lane that ends");
  }
  bool seen_start = false;
  for (size_t i = 0; i + 1 < route.size(); ++i) {
    if (std::count(at_start.begin(), at_start.end(), route[i])) seen_start = true;
    const Lane* a = sc.map.FindLane(route[i]);
    const int nb = f.lane_change_direction > 0 ? a->left_neighbor : a->right_neighbor;
    if (nb == route[i + 1] && seen_start) return true;
  }
  return Fail(why, "no lane change after the start in the expert's route");
}

void BuildNearMultiple(SceneBuilder& b) {
  Sampler& rng = b.rng();
  RoadScene s = BasicRoad(b, 3, 4, 40, 70);
  s.road.lanes_backward = rng.Int(1, 3);
  s.ego_lane = rng.Int(1, s.road.lanes_forward - 2);
  s.ego_speed = s.road.speed_limit * rng.Uniform(0.5, 0.8);
  s.density = rng.Uniform(5.0, 8.0);
  s.reserve_ahead = rng.Uniform(15.0, 25.0);
  s.reserve_behind = 10.0;
  BuildRoadScene(b, s);
}

bool CheckNearMultiple(const Scenario& sc, const ScenarioFacts&, std::string* why) {
  int best = 0;
  for (int k = sc.start_frame(); k < sc.num_frames; ++k) {
    if (EgoSpeed(sc, k) < 2.0) continue;
    const Vec2 c = EgoBoxAt(sc, k).center;
    int near = 0;
    for (const Agent& a : sc.agents) {
      if (a.type == AgentType::kVehicle && a.ValidAt(k) &&
          (a.states[k].position() - c).norm() < 20.0)
        ++near;
    }
    best = std::max(best, near);
  }
  if (best < 6)
    return Fail(why, "at most " + std::to_string(best) + " vehicles within 20 m while moving");
  return true;
}

}  // namespace

void RegisterRoadScenarioTypes(ScenarioTypeRegistry& r) {
  RegisterType(r, "following_lane_with_lead", "nuplan", "the ego follows a slower lead in its lane",
               BuildFollowing, CheckFollowing);
  RegisterType(r, "stopping_with_lead", "nuplan",
               "the lead brakes to a stop; the ego stops behind it", BuildStopping, CheckStopping);
  RegisterType(r, "behind_long_vehicle", "nuplan", "a truck or bus drives ahead of the ego",
               BuildLongVehicle, CheckLongVehicle);
  RegisterType(r, "high_magnitude_speed", "nuplan", "highway driving above 80 km/h", BuildHighSpeed,
               CheckHighSpeed);
  RegisterType(r, "low_magnitude_speed", "nuplan", "creeping in a stop-and-go queue", BuildLowSpeed,
               CheckLowSpeed);
  RegisterType(r, "high_lateral_acceleration", "nuplan", "a tight curve taken briskly",
               BuildLateral, CheckLateral);
  RegisterType(r, "traversing_pickup_dropoff", "nuplan",
               "passing a pick-up / drop-off bay with stopped cars", BuildPickupDropoff,
               CheckPickupDropoff);
  RegisterType(r, "waiting_for_pedestrian_to_cross", "nuplan", "the ego waits at a crosswalk",
               BuildWaitingPedestrian, CheckWaitingPedestrian);
  RegisterType(r, "changing_lane", "nuplan", "the ego changes into a neighbouring lane",
               BuildChangingLane, CheckChangingLane);
  RegisterType(r, "near_multiple_vehicles", "nuplan",
               "dense multi-lane traffic around the moving ego", BuildNearMultiple,
               CheckNearMultiple);
}

}  // namespace g2dp
