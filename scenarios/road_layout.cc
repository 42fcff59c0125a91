// Road and intersection layouts (see road_layout.h).
#include "scenarios/road_layout.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace g2dp {
namespace {

constexpr double kRefStep = 0.5;   // m between reference samples
constexpr double kLaneStep = 1.0;  // m between lane centreline points
constexpr double kShoulderWidth = 2.5;
constexpr double kBayWidth = 3.0;
constexpr double kWalkwayWidth = 2.5;
constexpr double kCrosswalkWidth = 4.0;
constexpr double kTaperLength = 50.0;

// Raised-cosine weight of one curve at s: 0 outside, 1 on the held part.
double CurveWeight(const RoadCurve& c, double s) {
  const double t = std::max(c.transition, 1e-3);
  if (s < c.s_begin - t || s > c.s_begin + c.length + t) return 0.0;
  if (s < c.s_begin) return 0.5 * (1.0 - std::cos(kPi * (s - (c.s_begin - t)) / t));
  if (s <= c.s_begin + c.length) return 1.0;
  return 0.5 * (1.0 + std::cos(kPi * (s - (c.s_begin + c.length)) / t));
}

struct IdCounter {
  int lane = 1;
  int roadblock = 1;
  int misc = 1;
};

Vec2 LeftNormal(double heading) { return {-std::sin(heading), std::cos(heading)}; }

// Points of a polyline offset by `offset` along the left normal of `center`.
std::vector<Vec2> Offset(const std::vector<Vec2>& center, double offset) {
  std::vector<Vec2> out(center.size());
  for (size_t i = 0; i < center.size(); ++i) {
    const size_t a = i == 0 ? 0 : i - 1;
    const size_t b = std::min(center.size() - 1, i + 1);
    const Vec2 d = center[b] - center[a];
    out[i] = center[i] + offset * LeftNormal(std::atan2(d.y(), d.x()));
  }
  return out;
}

Lane MakeLane(int id, std::vector<Vec2> center, double width, double speed_limit) {
  Lane lane;
  lane.id = id;
  lane.left_boundary = Offset(center, 0.5 * width);
  lane.right_boundary = Offset(center, -0.5 * width);
  lane.centerline = Polyline(std::move(center));
  lane.width = width;
  lane.speed_limit = speed_limit;
  return lane;
}

Lane* MutableLane(Map& map, int id) {
  for (Lane& lane : map.lanes) {
    if (lane.id == id) return &lane;
  }
  return nullptr;
}

void Link(Map& map, int from, int to) {
  MutableLane(map, from)->successors.push_back(to);
  MutableLane(map, to)->predecessors.push_back(from);
}

// Convex hull (Andrew's monotone chain), counter-clockwise.
Polygon ConvexHull(std::vector<Vec2> pts) {
  std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto cross = [](const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  Polygon hull(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i - 1]) <= 0) --k;
    hull[k++] = pts[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

// A strip polygon between lateral offsets d0 and d1 along the reference from s0 to s1.
Polygon Strip(const RoadLayout& layout, double s0, double s1, double d0, double d1) {
  Polygon poly;
  for (double s = s0; s < s1; s += kLaneStep) poly.push_back(layout.RoadPoint(s, d0));
  poly.push_back(layout.RoadPoint(s1, d0));
  for (double s = s1; s > s0; s -= kLaneStep) poly.push_back(layout.RoadPoint(s, d1));
  poly.push_back(layout.RoadPoint(s0, d1));
  return poly;
}

}  // namespace

bool RoadOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (lanes_forward < 1 || lanes_forward > 4) return fail("lanes_forward must be in 1..4");
  if (lanes_backward < 0 || lanes_backward > 4) return fail("lanes_backward must be in 0..4");
  if (lane_width < 2.5 || lane_width > 5.0) return fail("lane_width must be in [2.5, 5]");
  if (length < 50.0) return fail("length must be >= 50 m");
  if (section_length < 20.0) return fail("section_length must be >= 20 m");
  if (speed_limit <= 0.0) return fail("speed_limit must be > 0");
  if (lane_drop_section >= 0 && lanes_forward < 2) return fail("a lane drop needs >= 2 lanes");
  return true;
}

bool IntersectionOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (arms != 3 && arms != 4) return fail("arms must be 3 or 4");
  if (static_cast<int>(lanes_in.size()) < arms || static_cast<int>(lanes_out.size()) < arms) {
    return fail("lanes_in and lanes_out need one entry per arm");
  }
  for (int a = 0; a < arms; ++a) {
    if (lanes_in[a] < 1 || lanes_in[a] > 3 || lanes_out[a] < 1 || lanes_out[a] > 3) {
      return fail("lanes per arm must be in 1..3");
    }
  }
  if (arm_length < 40.0) return fail("arm_length must be >= 40 m");
  if (min_turn_radius < 0.0 || min_turn_radius > 40.0) {
    return fail("min_turn_radius must be in [0, 40] m");
  }
  if (speed_limit <= 0.0) return fail("speed_limit must be > 0");
  return true;
}

const char* TurnToString(Turn turn) {
  switch (turn) {
    case Turn::kStraight:
      return "straight";
    case Turn::kLeft:
      return "left";
    case Turn::kRight:
      return "right";
  }
  return "straight";
}

double SignalPlan::Cycle() const {
  double c = 0.0;
  for (double g : green) c += g + yellow + all_red;
  return c;
}

TrafficLightState SignalPlan::StateOf(int arm, double t) const {
  const double cycle = Cycle();
  if (cycle <= 0.0 || arm < 0 || arm >= static_cast<int>(green.size())) {
    return TrafficLightState::kUnknown;
  }
  double p = std::fmod(t + offset, cycle);
  if (p < 0.0) p += cycle;
  double start = 0.0;
  for (int i = 0; i < arm; ++i) start += green[i] + yellow + all_red;
  const double u = p - start;
  if (u >= 0.0 && u < green[arm]) return TrafficLightState::kGreen;
  if (u >= green[arm] && u < green[arm] + yellow) return TrafficLightState::kYellow;
  return TrafficLightState::kRed;
}

double SignalPlan::NextGreen(int arm, double t) const {
  for (double tt = t; tt < t + 2.0 * Cycle() + 1.0; tt += 0.05) {
    if (StateOf(arm, tt) == TrafficLightState::kGreen) return tt;
  }
  return t;
}

Vec2 RoadLayout::RoadPoint(double s, double d) const {
  const int n = static_cast<int>(reference.size());
  const double u = std::clamp(s / kRefStep, 0.0, n - 1.0);
  const int i = std::min(n - 2, static_cast<int>(u));
  const double t = u - i;
  const Vec2 p = reference[i] + t * (reference[i + 1] - reference[i]);
  return p + d * LeftNormal(RoadHeading(s));
}

double RoadLayout::RoadHeading(double s) const {
  const int n = static_cast<int>(reference_heading.size());
  const double u = std::clamp(s / kRefStep, 0.0, n - 1.0);
  const int i = std::min(n - 2, static_cast<int>(u));
  const double t = u - i;
  return reference_heading[i] + t * (reference_heading[i + 1] - reference_heading[i]);
}

std::vector<int> RoadLayout::ForwardChain(int section, int j) const {
  std::vector<int> ids;
  for (int k = section; k < static_cast<int>(forward.size()); ++k) {
    if (j >= static_cast<int>(forward[k].size())) break;
    ids.push_back(forward[k][j]);
    if (std::count(dead_end_lanes.begin(), dead_end_lanes.end(), forward[k][j])) break;
  }
  return ids;
}

std::vector<int> RoadLayout::BackwardChain(int section, int j) const {
  std::vector<int> ids;
  for (int k = section; k >= 0; --k) {
    if (j >= static_cast<int>(backward[k].size())) break;
    ids.push_back(backward[k][j]);
  }
  return ids;
}

const RoadLayout::Movement* RoadLayout::FindMovement(int from_arm, Turn turn, int from_lane) const {
  for (const Movement& m : movements) {
    if (m.from_arm == from_arm && m.turn == turn && (from_lane < 0 || m.from_lane == from_lane)) {
      return &m;
    }
  }
  return nullptr;
}

void RoadLayout::FillLightStates(int num_frames, int history_frames, double dt) {
  for (TrafficLight& light : map.traffic_lights) {
    const Lane* lane = map.FindLane(light.lane_ids.front());
    int arm = -1;
    for (const Movement& m : movements) {
      if (lane && m.connector == lane->id) arm = m.from_arm;
    }
    light.states.resize(num_frames);
    for (int k = 0; k < num_frames; ++k) {
      light.states[k] = signals.StateOf(arm, (k - history_frames) * dt);
    }
  }
}

RoadLayout BuildRoad(const RoadOptions& o) {
  RoadLayout layout;
  layout.speed_limit = o.speed_limit;
  layout.lane_width = o.lane_width;
  // Reference line by integrating the curvature profile.
  const int n = static_cast<int>(std::ceil(o.length / kRefStep)) + 1;
  layout.reference.resize(n);
  layout.reference_heading.resize(n);
  Vec2 p = Vec2::Zero();
  double heading = 0.0;
  for (int i = 0; i < n; ++i) {
    layout.reference[i] = p;
    layout.reference_heading[i] = heading;
    double k0 = 0.0, k1 = 0.0;
    for (const RoadCurve& c : o.curves) {
      k0 += c.curvature * CurveWeight(c, i * kRefStep);
      k1 += c.curvature * CurveWeight(c, (i + 1) * kRefStep);
    }
    const double mid = heading + 0.25 * (k0 + k1) * kRefStep;
    p += kRefStep * Vec2(std::cos(mid), std::sin(mid));
    heading += 0.5 * (k0 + k1) * kRefStep;
  }
  const double length = (n - 1) * kRefStep;
  const double w = o.lane_width;
  const int sections = std::max(1, static_cast<int>(std::ceil(length / o.section_length - 1e-9)));
  IdCounter ids;
  Map& map = layout.map;
  layout.forward.resize(sections);
  layout.backward.resize(sections);
  for (int k = 0; k < sections; ++k) {
    const double s0 = k * o.section_length;
    const double s1 = std::min(length, (k + 1) * o.section_length);
    layout.section_begin.push_back(s0);
    const int nf = (o.lane_drop_section >= 0 && k > o.lane_drop_section) ? o.lanes_forward - 1
                                                                         : o.lanes_forward;
    const int fwd_block = ids.roadblock++;
    for (int j = 0; j < nf; ++j) {
      const bool taper = k == o.lane_drop_section && j == nf - 1;
      const double taper_start = s1 - kTaperLength;
      auto width_at = [&](double s) {
        if (!taper || s <= taper_start) return w;
        return w - (w - 0.4) * (s - taper_start) / kTaperLength;
      };
      std::vector<Vec2> center, left, right;
      for (double s = s0;; s += kLaneStep) {
        const double ss = std::min(s, s1);
        const double wd = width_at(ss);
        center.push_back(layout.RoadPoint(ss, -(j * w + 0.5 * wd)));
        left.push_back(layout.RoadPoint(ss, -j * w));
        right.push_back(layout.RoadPoint(ss, -(j * w + wd)));
        if (ss >= s1) break;
      }
      Lane lane = MakeLane(ids.lane++, center, w, o.speed_limit);
      lane.left_boundary = left;
      lane.right_boundary = right;
      lane.roadblock_id = fwd_block;
      if (taper) layout.dead_end_lanes.push_back(lane.id);
      layout.forward[k].push_back(lane.id);
      map.lanes.push_back(std::move(lane));
    }
    const int back_block = ids.roadblock++;
    for (int j = 0; j < o.lanes_backward; ++j) {
      std::vector<Vec2> center, left, right;
      for (double s = s1;; s -= kLaneStep) {
        const double ss = std::max(s, s0);
        center.push_back(layout.RoadPoint(ss, j * w + 0.5 * w));
        left.push_back(layout.RoadPoint(ss, j * w));
        right.push_back(layout.RoadPoint(ss, (j + 1) * w));
        if (ss <= s0) break;
      }
      Lane lane = MakeLane(ids.lane++, center, w, o.speed_limit);
      lane.left_boundary = left;
      lane.right_boundary = right;
      lane.roadblock_id = back_block;
      layout.backward[k].push_back(lane.id);
      map.lanes.push_back(std::move(lane));
    }
  }
  map.BuildIndex();
  // Topology.
  for (int k = 0; k < sections; ++k) {
    const auto& f = layout.forward[k];
    const auto& b = layout.backward[k];
    for (size_t j = 0; j < f.size(); ++j) {
      Lane* lane = MutableLane(map, f[j]);
      lane->left_neighbor = j > 0 ? f[j - 1] : -1;
      lane->right_neighbor = j + 1 < f.size() ? f[j + 1] : -1;
      if (k + 1 < sections && j < layout.forward[k + 1].size())
        Link(map, f[j], layout.forward[k + 1][j]);
    }
    for (size_t j = 0; j < b.size(); ++j) {
      Lane* lane = MutableLane(map, b[j]);
      lane->left_neighbor = j > 0 ? b[j - 1] : -1;
      lane->right_neighbor = j + 1 < b.size() ? b[j + 1] : -1;
      if (k > 0 && j < layout.backward[k - 1].size()) Link(map, b[j], layout.backward[k - 1][j]);
    }
  }
  for (const Lane& lane : map.lanes) map.drivable_area.push_back(lane.AsPolygon());
  // Shoulder, pick-up / drop-off bay, walkways, crosswalks.
  const double wf = o.lanes_forward * w;
  const double wb = o.lanes_backward * w;
  double right_edge = wf;
  if (o.shoulder) {
    const Polygon shoulder = Strip(layout, 0.0, length, -wf, -(wf + kShoulderWidth));
    map.drivable_area.push_back(shoulder);
    layout.bays.push_back(shoulder);
    right_edge = wf + kShoulderWidth;
  }
  if (o.pudo_begin >= 0.0) {
    const double b0 = o.pudo_begin;
    const double b1 = std::min(length - 1.0, o.pudo_begin + o.pudo_length);
    Polygon bay;
    const double taper = 8.0;
    for (double s = b0; s <= b1; s += kLaneStep) bay.push_back(layout.RoadPoint(s, -wf));
    for (double s = b1; s >= b0; s -= kLaneStep) {
      const double depth = std::min({1.0, (s - b0) / taper, (b1 - s) / taper});
      bay.push_back(layout.RoadPoint(s, -(wf + std::max(0.05, depth) * kBayWidth)));
    }
    map.drivable_area.push_back(bay);
    layout.bays.push_back(bay);
    // The zone: the kerb lane beside the bay and the bay itself (a map layer, core/map.h).
    map.pickup_zones.push_back({ids.misc++, Strip(layout, b0, b1, -(wf - w), -(wf + kBayWidth))});
    right_edge = std::max(right_edge, wf + kBayWidth);
  }
  if (o.walkways) {
    map.walkways.push_back(
        {ids.misc++, Strip(layout, 0.0, length, -right_edge, -(right_edge + kWalkwayWidth))});
    map.walkways.push_back({ids.misc++, Strip(layout, 0.0, length, wb, wb + kWalkwayWidth)});
  }
  for (double sc : o.crosswalks) {
    if (sc < 5.0 || sc > length - 5.0) continue;
    const int id = ids.misc++;
    map.crosswalks.push_back({id, Strip(layout, sc - 0.5 * kCrosswalkWidth,
                                        sc + 0.5 * kCrosswalkWidth, -right_edge, wb)});
    layout.crossings.push_back(
        {layout.RoadPoint(sc, -(right_edge + 1.2)), layout.RoadPoint(sc, wb + 1.2), id});
  }
  return layout;
}

namespace {

// Smallest radius of QuinticConnector's 90-degree turn over its tangent leg (h = 0.3 leg):
// measured 0.853 for legs of 3 to 10 m (the shape scales with the leg).
constexpr double kQuinticRadiusPerLeg = 0.85;

// Quintic Bezier from p0 (direction t0) to p5 (direction t5) with zero end curvature. Each end's
// control points lie 0.3 and 0.6 of its own tangent leg (the distance to where the two tangent
// lines meet) along its tangent; chord / 2.5 when they do not meet ahead.
std::vector<Vec2> QuinticConnector(const Vec2& p0, const Vec2& t0, const Vec2& p5, const Vec2& t5) {
  const double chord = (p5 - p0).norm();
  double leg0 = chord / 2.5, leg5 = chord / 2.5;
  const double denom = t0.x() * t5.y() - t0.y() * t5.x();
  if (std::abs(denom) > 0.2) {
    const Vec2 r = p5 - p0;
    const double a0 = (r.x() * t5.y() - r.y() * t5.x()) / denom;
    const double a5 = (t0.x() * r.y() - t0.y() * r.x()) / denom;
    if (a0 > 0.0 && a5 > 0.0) {
      leg0 = a0;
      leg5 = a5;
    }
  }
  const double h0 = 0.3 * leg0, h5 = 0.3 * leg5;
  const std::array<Vec2, 6> c = {
      p0, p0 + h0 * t0, p0 + 2.0 * h0 * t0, p5 - 2.0 * h5 * t5, p5 - h5 * t5, p5};
  const int count = std::max(8, static_cast<int>(std::ceil(chord * 1.6 / 0.5)));
  std::vector<Vec2> pts;
  const double binom[6] = {1, 5, 10, 10, 5, 1};
  for (int i = 0; i <= count; ++i) {
    const double u = static_cast<double>(i) / count;
    Vec2 q = Vec2::Zero();
    for (int k = 0; k < 6; ++k) q += binom[k] * std::pow(u, k) * std::pow(1.0 - u, 5 - k) * c[k];
    pts.push_back(q);
  }
  return pts;
}

}  // namespace

RoadLayout BuildIntersection(const IntersectionOptions& o, const SignalPlan& signals) {
  RoadLayout layout;
  layout.is_intersection = true;
  layout.speed_limit = o.speed_limit;
  layout.lane_width = o.lane_width;
  layout.signals = signals;
  const double w = o.lane_width;
  Map& map = layout.map;
  IdCounter ids;
  double max_half = 0.0;
  for (int a = 0; a < o.arms; ++a)
    max_half = std::max(max_half, std::max(o.lanes_in[a], o.lanes_out[a]) * w);
  // Core radius: room for the crosswalks, and a right-turn connector from the outermost lane
  // (tangent leg at least r0 - max_half + w / 2) whose quintic's smallest radius,
  // kQuinticRadiusPerLeg x leg, is at least min_turn_radius.
  const double r0 = std::max(max_half + 1.5 + (o.crosswalks ? 5.0 : 0.0),
                             max_half - 0.5 * w + o.min_turn_radius / kQuinticRadiusPerLeg);
  layout.core_radius = r0;
  const double angles[4] = {0.0, 0.5 * kPi, kPi, 1.5 * kPi};
  std::vector<Vec2> hull_pts;
  for (int a = 0; a < o.arms; ++a) {
    RoadLayout::Arm arm;
    arm.angle = WrapAngle(o.rotation + angles[a]);
    const Vec2 u(std::cos(arm.angle), std::sin(arm.angle));
    const Vec2 nrm = LeftNormal(arm.angle);
    const int in_block = ids.roadblock++;
    const int out_block = ids.roadblock++;
    for (int k = 0; k < o.lanes_in[a]; ++k) {
      std::vector<Vec2> c;
      const int count = static_cast<int>(std::lround(o.arm_length / kLaneStep));
      for (int i = 0; i <= count; ++i)
        c.push_back(u * (r0 + o.arm_length - i * kLaneStep) + nrm * (w * (k + 0.5)));
      Lane lane = MakeLane(ids.lane++, c, w, o.speed_limit);
      lane.roadblock_id = in_block;
      arm.incoming.push_back(lane.id);
      map.lanes.push_back(std::move(lane));
      hull_pts.push_back(u * r0 + nrm * (w * k));
      hull_pts.push_back(u * r0 + nrm * (w * (k + 1)));
    }
    for (int m = 0; m < o.lanes_out[a]; ++m) {
      std::vector<Vec2> c;
      const int count = static_cast<int>(std::lround(o.arm_length / kLaneStep));
      for (int i = 0; i <= count; ++i)
        c.push_back(u * (r0 + i * kLaneStep) - nrm * (w * (m + 0.5)));
      Lane lane = MakeLane(ids.lane++, c, w, o.speed_limit);
      lane.roadblock_id = out_block;
      arm.outgoing.push_back(lane.id);
      map.lanes.push_back(std::move(lane));
      hull_pts.push_back(u * r0 - nrm * (w * m));
      hull_pts.push_back(u * r0 - nrm * (w * (m + 1)));
    }
    layout.arms.push_back(arm);
  }
  map.BuildIndex();
  for (RoadLayout::Arm& arm : layout.arms) {
    for (size_t k = 0; k < arm.incoming.size(); ++k) {
      Lane* lane = MutableLane(map, arm.incoming[k]);
      lane->left_neighbor = k > 0 ? arm.incoming[k - 1] : -1;
      lane->right_neighbor = k + 1 < arm.incoming.size() ? arm.incoming[k + 1] : -1;
    }
    for (size_t m = 0; m < arm.outgoing.size(); ++m) {
      Lane* lane = MutableLane(map, arm.outgoing[m]);
      lane->left_neighbor = m > 0 ? arm.outgoing[m - 1] : -1;
      lane->right_neighbor = m + 1 < arm.outgoing.size() ? arm.outgoing[m + 1] : -1;
    }
  }
  // Connectors.
  const int intersection_id = 1;
  for (int i = 0; i < o.arms; ++i) {
    const int conn_block_base = ids.roadblock;
    ids.roadblock += 3;
    for (int j = 0; j < o.arms; ++j) {
      if (i == j) continue;
      const RoadLayout::Arm& from = layout.arms[i];
      const RoadLayout::Arm& to = layout.arms[j];
      const double turn_angle = WrapAngle(to.angle - (from.angle + kPi));
      Turn turn = Turn::kStraight;
      if (turn_angle > 0.5) turn = Turn::kLeft;
      if (turn_angle < -0.5) turn = Turn::kRight;
      std::vector<std::pair<int, int>> pairs;
      const int ni = static_cast<int>(from.incoming.size());
      const int no = static_cast<int>(to.outgoing.size());
      if (turn == Turn::kLeft) pairs.push_back({0, 0});
      if (turn == Turn::kRight) pairs.push_back({ni - 1, no - 1});
      if (turn == Turn::kStraight) {
        for (int k = 0; k < ni; ++k) pairs.push_back({k, std::min(k, no - 1)});
      }
      for (const auto& [k, m] : pairs) {
        const Lane* in = map.FindLane(from.incoming[k]);
        const Lane* out = map.FindLane(to.outgoing[m]);
        const Vec2 p0 = in->centerline.points().back();
        const Vec2 p5 = out->centerline.points().front();
        const Vec2 t0(std::cos(from.angle + kPi), std::sin(from.angle + kPi));
        const Vec2 t5(std::cos(to.angle), std::sin(to.angle));
        Lane conn = MakeLane(ids.lane++, QuinticConnector(p0, t0, p5, t5), w, o.speed_limit);
        conn.is_connector = true;
        conn.intersection_id = intersection_id;
        conn.roadblock_id = conn_block_base + static_cast<int>(turn);
        layout.movements.push_back({i, j, in->id, out->id, conn.id, turn});
        map.lanes.push_back(std::move(conn));
      }
    }
  }
  map.BuildIndex();
  for (const RoadLayout::Movement& m : layout.movements) {
    Link(map, m.from_lane, m.connector);
    Link(map, m.connector, m.to_lane);
  }
  // Traffic lights: one per incoming lane, controlling its connectors.
  for (int a = 0; a < o.arms; ++a) {
    for (int lane_id : layout.arms[a].incoming) {
      TrafficLight light;
      light.id = ids.misc++;
      for (const RoadLayout::Movement& m : layout.movements) {
        if (m.from_lane == lane_id) light.lane_ids.push_back(m.connector);
      }
      const Lane* lane = map.FindLane(lane_id);
      light.stop_line_center = lane->centerline.points().back();
      light.stop_line_heading = lane->centerline.HeadingAt(lane->centerline.length());
      if (!light.lane_ids.empty()) map.traffic_lights.push_back(std::move(light));
    }
  }
  const Polygon core = ConvexHull(hull_pts);
  map.intersections.push_back({intersection_id, core});
  for (const Lane& lane : map.lanes) map.drivable_area.push_back(lane.AsPolygon());
  map.drivable_area.push_back(core);
  // Crosswalks across each arm just inside the stop lines, walkways along each arm.
  for (int a = 0; a < o.arms; ++a) {
    const double angle = layout.arms[a].angle;
    const Vec2 u(std::cos(angle), std::sin(angle));
    const Vec2 nrm = LeftNormal(angle);
    const double w_in = o.lanes_in[a] * w;
    const double w_out = o.lanes_out[a] * w;
    auto pt = [&](double r, double d) -> Vec2 { return u * r + nrm * d; };
    if (o.crosswalks) {
      const double r_lo = r0 - 0.5 - kCrosswalkWidth;
      const double r_hi = r0 - 0.5;
      const int id = ids.misc++;
      map.crosswalks.push_back(
          {id, {pt(r_lo, -w_out), pt(r_hi, -w_out), pt(r_hi, w_in), pt(r_lo, w_in)}});
      const double rc = 0.5 * (r_lo + r_hi);
      layout.crossings.push_back({pt(rc, -(w_out + 1.2)), pt(rc, w_in + 1.2), id});
    }
    if (o.walkways) {
      const double r_lo = r0 - 6.0;
      const double r_hi = r0 + o.arm_length;
      map.walkways.push_back({ids.misc++,
                              {pt(r_lo, w_in), pt(r_hi, w_in), pt(r_hi, w_in + kWalkwayWidth),
                               pt(r_lo, w_in + kWalkwayWidth)}});
      map.walkways.push_back({ids.misc++,
                              {pt(r_lo, -w_out - kWalkwayWidth), pt(r_hi, -w_out - kWalkwayWidth),
                               pt(r_hi, -w_out), pt(r_lo, -w_out)}});
    }
  }
  return layout;
}

}  // namespace g2dp
