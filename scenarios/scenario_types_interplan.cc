// interPlan scenario types: nudging around a parked vehicle that sticks into the ego's lane,
// dense (high) traffic, and a pedestrian jaywalking in front of the ego.
#include <algorithm>
#include <cmath>

#include "scenarios/scenario_types_common.h"

namespace g2dp {
namespace {

void BuildNudge(SceneBuilder& b) {
  Sampler& rng = b.rng();
  RoadScene s;
  s.road.lanes_forward = 1;
  s.road.lanes_backward = rng.Int(1, 2);
  s.road.speed_limit = b.SpeedLimit(30, 50);
  s.road.length = RoadLengthFor(s.road.speed_limit, s.ego_s);
  s.road.shoulder = true;
  s.ego_speed = s.road.speed_limit * rng.Uniform(0.6, 0.8);
  s.density = rng.Uniform(0.1, 0.45) * (1.0 + b.difficulty());
  s.reserve_ahead = 120.0;
  s.cyclists = false;
  BuildRoadScene(b, s);
  RoadLayout& layout = b.layout();
  const double w = layout.lane_width;
  const double at = s.ego_s + rng.Uniform(45.0, 75.0);
  const double width = rng.Uniform(1.8, 2.0);
  const double protrusion = rng.Uniform(0.5, 1.2);
  const double d = -(w + 0.5 * width - protrusion);  // lane spans [-w, 0]
  const Vec2 p = layout.RoadPoint(at, d);
  Actor car = b.Parked({p.x(), p.y(), layout.RoadHeading(at) + rng.Uniform(-0.05, 0.05)},
                       rng.Uniform(4.4, 5.2), width, AgentType::kVehicle);
  const int id = car.id;
  if (b.Place(car, 0.3)) b.facts().parked_id = id;
  // More parked cars on the shoulder, clear of the lane.
  for (int i = 0; i < rng.Int(0, 3); ++i) {
    const double sp = at + (rng.Bernoulli(0.5) ? 1.0 : -1.0) * rng.Uniform(12.0, 60.0);
    const Vec2 q = layout.RoadPoint(sp, -(w + 1.25));
    b.Place(b.Parked({q.x(), q.y(), layout.RoadHeading(sp)}, rng.Uniform(4.3, 5.0), 1.85,
                     AgentType::kVehicle),
            0.5);
  }
  if (rng.Bernoulli(0.5)) {
    const double sc = at - rng.Uniform(6.0, 9.0);
    const Vec2 q = layout.RoadPoint(sc, -(w + 0.6));
    b.Place(b.Parked({q.x(), q.y(), 0.0}, 0.4, 0.4, AgentType::kStaticObject), 0.2);
  }
}

bool CheckNudge(const Scenario& sc, const ScenarioFacts& f, std::string* why) {
  const Agent* parked = AgentById(sc, f.parked_id);
  if (!parked) return Fail(why, "no parked vehicle");
  const EgoPathFrame path(sc);
  double s = 0.0, d = 0.0;
  path.Project(parked->states[sc.start_frame()].position(), &s, &d);
  if (path.EgoS(sc.last_frame()) < s + 0.5 * parked->length + 2.0)
    return Fail(why, "the ego does not pass the parked vehicle");
  if (path.EgoS(sc.start_frame()) > s - 10.0)
    return Fail(why, "the parked vehicle is not ahead at the start");
  return true;
}

void BuildHighTraffic(SceneBuilder& b) {
  Sampler& rng = b.rng();
  RoadScene s;
  s.road.lanes_forward = rng.Int(2, 4);
  s.road.lanes_backward = rng.Int(1, 3);
  s.road.speed_limit = b.SpeedLimit(30, 60);
  s.road.length = RoadLengthFor(s.road.speed_limit, s.ego_s);
  s.road.curves = GentleCurves(rng, s.road.length, 0.3, 300.0);
  s.ego_lane = rng.Int(0, s.road.lanes_forward - 1);
  s.ego_speed = s.road.speed_limit * rng.Uniform(0.4, 0.6);
  s.density = rng.Uniform(7.0, 10.0);
  s.reserve_ahead = rng.Uniform(12.0, 20.0);
  s.reserve_behind = 8.0;
  s.walkers = rng.Int(0, 4);
  BuildRoadScene(b, s);
  if (rng.Bernoulli(0.5)) {
    int dir = rng.Bernoulli(0.5) ? 1 : -1;
    if (s.ego_lane == 0) dir = -1;
    if (s.ego_lane == s.road.lanes_forward - 1) dir = 1;
    b.plan().lane_change_direction = dir;
    b.plan().lane_change_time = rng.Uniform(0.5, 6.0);
  }
}

bool CheckHighTraffic(const Scenario& sc, const ScenarioFacts&, std::string* why) {
  const Vec2 c = EgoBoxAt(sc, sc.start_frame()).center;
  int near = 0;
  for (const Agent& a : sc.agents) {
    if (a.type == AgentType::kVehicle && a.ValidAt(sc.start_frame()) &&
        (a.states[sc.start_frame()].position() - c).norm() < 50.0) {
      ++near;
    }
  }
  if (near < 12) return Fail(why, std::to_string(near) + " vehicles within 50 m at the start");
  return true;
}

void BuildJaywalk(SceneBuilder& b) {
  Sampler& rng = b.rng();
  RoadScene s;
  s.road.lanes_forward = rng.Int(1, 2);
  s.road.lanes_backward = rng.Int(1, 2);
  s.road.speed_limit = b.SpeedLimit(30, 50);
  s.road.length = RoadLengthFor(s.road.speed_limit, s.ego_s);
  s.road.shoulder = rng.Bernoulli(0.5);
  s.ego_lane = s.road.lanes_forward - 1 - rng.Int(0, s.road.lanes_forward - 1);
  s.ego_speed = std::min(s.road.speed_limit * 0.9, rng.Uniform(7.0, 11.0));
  s.density = rng.Uniform(0.5, 1.5);
  s.reserve_ahead = 110.0;
  s.cyclists = false;
  BuildRoadScene(b, s);
  RoadLayout& layout = b.layout();
  const double w = layout.lane_width;
  const double wf = s.road.lanes_forward * w;
  const double wb = s.road.lanes_backward * w;
  const double right_edge = wf + (s.road.shoulder ? 2.5 : 0.0);
  const double at = s.ego_s + rng.Uniform(55.0, 85.0);
  if (s.road.shoulder) {
    // Parked cars on the shoulder around the crossing point hide the pedestrian.
    for (double sp : {at - rng.Uniform(6.0, 8.0), at + rng.Uniform(4.0, 7.0)}) {
      const Vec2 q = layout.RoadPoint(sp, -(wf + 1.25));
      b.Place(b.Parked({q.x(), q.y(), layout.RoadHeading(sp)}, rng.Uniform(4.3, 5.0), 1.85,
                       AgentType::kVehicle),
              0.5);
    }
  }
  const Crossing crossing{layout.RoadPoint(at, -(right_edge + 1.2)), layout.RoadPoint(at, wb + 1.2),
                          -1};
  Pedestrian p = b.Crosser(crossing, rng.Bernoulli(0.3), -2.0);
  p.speed = rng.Uniform(1.3, 2.0);
  const double v = s.ego_speed;
  p.ego_decel = 3.0;
  p.trigger_ego_distance = v * v / (2.0 * (2.6 - 0.4 * b.difficulty())) + v + 18.0;
  p.other_decel = 4.0;
  b.RemoveApproaching(0.5 * (crossing.from + crossing.to), 150.0);
  b.facts().pedestrian_id = p.id;
  b.AddPedestrian(p);
}

bool CheckJaywalk(const Scenario& sc, const ScenarioFacts& f, std::string* why) {
  const Agent* ped = AgentById(sc, f.pedestrian_id);
  if (!ped) return Fail(why, "no pedestrian");
  const EgoPathFrame path(sc);
  int in_path = 0;
  double min_speed = 1e9;
  for (int k = sc.start_frame(); k < sc.num_frames; ++k) {
    const double gap = path.GapAhead(*ped, k, 3.0);
    if (gap > -1.0 && gap < 40.0 && ped->states[k].speed() > 0.3) {
      ++in_path;
      min_speed = std::min(min_speed, EgoSpeed(sc, k));
    }
    for (const Crosswalk& c : sc.map.crosswalks) {
      if (Contains(c.polygon, ped->states[k].position()))
        return Fail(why, "the pedestrian uses a crosswalk");
    }
  }
  if (in_path < 5) return Fail(why, "the pedestrian is not in the ego's path ahead");
  const double v0 = EgoSpeed(sc, sc.start_frame());
  if (min_speed > 0.7 * std::max(v0, 1.0))
    return Fail(why, "the ego does not slow for the pedestrian");
  return true;
}

}  // namespace

void RegisterInterplanScenarioTypes(ScenarioTypeRegistry& r) {
  RegisterType(r, "nudge_around_parked_vehicle", "interplan",
               "a parked vehicle sticks into the ego's lane; the ego nudges around it", BuildNudge,
               CheckNudge);
  RegisterType(r, "high_traffic", "interplan", "dense traffic on every lane around the ego",
               BuildHighTraffic, CheckHighTraffic);
  RegisterType(r, "jaywalking_pedestrian", "interplan",
               "a pedestrian crosses mid-block in front of the ego", BuildJaywalk, CheckJaywalk);
}

}  // namespace g2dp
