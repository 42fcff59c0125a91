// Hand-built scenes for the evaluation tests (see test_scenes.h).
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "tests/evaluation/test_scenes.h"

namespace g2dp::testing {

Lane StraightLane(int id, double x0, double x1, double y, int roadblock, double speed_limit) {
  Lane lane;
  lane.id = id;
  std::vector<Vec2> points;
  const int n = static_cast<int>(std::ceil((x1 - x0) / 2.0));
  for (int k = 0; k <= n; ++k) points.emplace_back(x0 + (x1 - x0) * k / n, y);
  lane.centerline = Polyline(points);
  for (const Vec2& p : points) {
    lane.left_boundary.emplace_back(p.x(), y + 0.5 * kLaneWidth);
    lane.right_boundary.emplace_back(p.x(), y - 0.5 * kLaneWidth);
  }
  lane.width = kLaneWidth;
  lane.speed_limit = speed_limit;
  lane.roadblock_id = roadblock;
  return lane;
}

Lane SegmentLane(int id, const Vec2& a, const Vec2& b, int roadblock, double speed_limit,
                 bool is_connector) {
  Lane lane;
  lane.id = id;
  const Vec2 d = b - a;
  const Vec2 left = Vec2(-d.y(), d.x()).normalized() * (0.5 * kLaneWidth);
  const int n = static_cast<int>(std::ceil(d.norm() / 2.0));
  std::vector<Vec2> points;
  for (int k = 0; k <= n; ++k) {
    points.push_back(a + d * (static_cast<double>(k) / n));
    lane.left_boundary.push_back(points.back() + left);
    lane.right_boundary.push_back(points.back() - left);
  }
  lane.centerline = Polyline(points);
  lane.width = kLaneWidth;
  lane.speed_limit = speed_limit;
  lane.roadblock_id = roadblock;
  lane.is_connector = is_connector;
  if (is_connector) lane.intersection_id = 1;
  return lane;
}

Map ForkIntersection(double lane3_speed_limit) {
  Map map;
  Lane l1 = SegmentLane(1, {-100, 0}, {0, 0}, 10, 10.0, false);
  Lane c11 = SegmentLane(11, {0, 0}, {20, 0}, 20, 5.0, true);
  Lane c12 = SegmentLane(12, {0, 0}, {20, 8}, 21, 5.0, true);
  Lane l2 = SegmentLane(2, {20, 0}, {200, 0}, 30, 20.0, false);
  Lane l3 = SegmentLane(3, {20, 8}, {200, 8}, 31, lane3_speed_limit, false);
  l1.successors = {11, 12};
  c11.predecessors = {1};
  c11.successors = {2};
  c12.predecessors = {1};
  c12.successors = {3};
  l2.predecessors = {11};
  l3.predecessors = {12};
  map.lanes = {l1, c11, c12, l2, l3};
  map.intersections.push_back({1, {{0, -4}, {20, -4}, {20, 12}, {0, 12}}});
  const double h = 0.5 * kLaneWidth;
  map.drivable_area = {{{-100, -h}, {0, -h}, {0, h}, {-100, h}},
                       {{0, -4}, {20, -4}, {20, 12}, {0, 12}},
                       {{20, -h}, {200, -h}, {200, h}, {20, h}},
                       {{20, 8 - h}, {200, 8 - h}, {200, 8 + h}, {20, 8 + h}}};
  map.BuildIndex();
  return map;
}

Map StraightRoad(int num_lanes, double x0, double x1, double speed_limit, int roadblock) {
  Map map;
  for (int k = 0; k < num_lanes; ++k) {
    Lane lane = StraightLane(1 + k, x0, x1, k * kLaneWidth, roadblock, speed_limit);
    lane.left_neighbor = k + 1 < num_lanes ? 2 + k : -1;
    lane.right_neighbor = k > 0 ? k : -1;
    map.lanes.push_back(lane);
  }
  const double lo = -0.5 * kLaneWidth;
  const double hi = (num_lanes - 0.5) * kLaneWidth;
  map.drivable_area.push_back({{x0, lo}, {x1, lo}, {x1, hi}, {x0, hi}});
  map.BuildIndex();
  return map;
}

EgoState Ego(double time, double x, double y, double heading, double speed, double ax) {
  EgoState e;
  e.time = time;
  e.pose = {x, y, heading};
  e.vx = speed;
  e.ax = ax;
  return e;
}

double RearAxleForCenter(double center_x) {
  return center_x - VehicleParameters{}.rear_axle_to_center();
}

TrackedObject Object(int id, AgentType type, double x, double y, double heading, double speed,
                     double length, double width) {
  TrackedObject o;
  o.id = id;
  o.type = type;
  o.box = OrientedBox{Vec2(x, y), heading, length, width};
  o.velocity = speed * Vec2(std::cos(heading), std::sin(heading));
  return o;
}

MetricInput StillSamples(const MapIndex* map, const EgoState& ego,
                         const std::vector<TrackedObject>& objects, int n) {
  MetricInput in;
  in.map = map;
  for (int i = 0; i < n; ++i) {
    EgoState e = ego;
    e.time = 0.1 * i;
    in.ego.push_back(e);
    in.objects.push_back(objects);
  }
  return in;
}

nlohmann::json ReadGolden(const std::string& name) {
  const std::string path = std::string(G2DP_SOURCE_DIR) + "/tests/evaluation/golden/" + name;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  return nlohmann::json::parse(in);
}

MetricInput StraightDrive(const MapIndex* map, int n, double x0, double y, double speed) {
  MetricInput in;
  in.map = map;
  for (int i = 0; i < n; ++i) in.ego.push_back(Ego(0.1 * i, x0 + speed * 0.1 * i, y, 0.0, speed));
  in.objects.assign(n, {});
  return in;
}

Scenario StraightScenario(double speed, double lead_gap, double lead_speed, int future_frames) {
  Scenario s;
  s.id = "straight";
  s.type = "following_lane_with_lead";
  s.dt = 0.1;
  s.history_frames = 20;
  s.num_frames = 20 + future_frames;
  s.map = StraightRoad(2, -100.0, 400.0, 15.0);
  for (int f = 0; f < s.num_frames; ++f) {
    const double t = s.TimeOf(f);
    s.expert_log.push_back(Ego(t, speed * t, 0.0, 0.0, speed));
  }
  s.ego_initial = s.expert_log[s.start_frame()];
  if (lead_gap > 0.0) {
    Agent lead;
    lead.id = 7;
    lead.type = AgentType::kVehicle;
    for (int f = 0; f < s.num_frames; ++f) {
      const double t = s.TimeOf(f);
      AgentState st;
      st.x = s.ego_vehicle.rear_axle_to_center() + lead_gap + lead_speed * t;
      st.vx = lead_speed;
      st.valid = true;
      lead.states.push_back(st);
    }
    s.agents.push_back(lead);
  }
  s.route.lane_ids = {1};
  return s;
}

}  // namespace g2dp::testing
