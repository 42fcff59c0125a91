// Procedural road layouts: straight and curved multi-lane roads with opposing traffic, lane drops,
// a pick-up / drop-off bay, shoulders, crosswalks and walkways; and signalised four-way and T
// intersections with lane connectors, crosswalks and per-frame traffic-light states.
//
// Geometry. A road follows a reference line c(s) whose curvature kappa(s) is a sum of curves, each
// ramped in and out over `transition` metres with a cosine blend, so heading and curvature are
// continuous. Forward lane j (0 = next to the centre line) has its centreline at lateral offset
// -(w/2 + j w) from c, backward lane j at +(w/2 + j w), travelling the other way. Intersection
// arms radiate from the centre; connectors are quintic Bezier curves whose first and last three
// control points are collinear with the lanes they join, so curvature is zero where they meet.
#pragma once

#include <string>
#include <vector>

#include "core/map.h"

namespace g2dp {

// One curve of a road: curvature `curvature` (1/m, left positive) held from s_begin for `length`
// metres, reached over `transition` metres before and left over `transition` metres after.
struct RoadCurve {
  double s_begin = 0.0;
  double length = 0.0;
  double curvature = 0.0;
  double transition = 30.0;
};

struct RoadOptions {
  int lanes_forward = 2;         // 1..4
  int lanes_backward = 1;        // 0..4
  double lane_width = 3.5;       // m
  double length = 400.0;         // m
  double section_length = 80.0;  // m per roadblock section
  double speed_limit = 13.9;     // m/s
  std::vector<RoadCurve> curves;
  int lane_drop_section = -1;  // the outer forward lane ends (tapered) at the end of this section
  double pudo_begin = -1.0;    // pick-up / drop-off bay beside the forward lanes from here (m)
  double pudo_length = 50.0;
  bool shoulder = false;           // 2.5 m drivable shoulder right of the forward lanes
  std::vector<double> crosswalks;  // arc lengths of crosswalks
  bool walkways = true;

  template <typename V>
  void Visit(V& v) {
    v("lanes_forward", lanes_forward, "lanes in the ego's direction (1..4)");
    v("lanes_backward", lanes_backward, "lanes in the opposing direction (0..4)");
    v("lane_width", lane_width, "lane width (m)");
    v("length", length, "road length (m)");
    v("section_length", section_length, "length of one roadblock section (m)");
    v("speed_limit", speed_limit, "speed limit (m/s)");
    v("lane_drop_section", lane_drop_section, "section at whose end the outer lane ends (-1 none)");
    v("pudo_begin", pudo_begin, "start of the pick-up / drop-off bay (m, -1 none)");
    v("pudo_length", pudo_length, "length of the pick-up / drop-off bay (m)");
    v("shoulder", shoulder, "drivable shoulder right of the forward lanes");
    v("crosswalks", crosswalks, "arc lengths of crosswalks (m)");
    v("walkways", walkways, "walkways on both sides");
  }
  bool IsValid(std::string* error) const;
};

// Split-phase signal plan: arms get green one after another (green, then 3 s yellow, then an
// all-red clearance), so no two vehicle movements of different arms conflict. The state of arm a
// at time t (s, 0 = scenario start) follows from the cycle position (t + offset) mod cycle.
struct SignalPlan {
  std::vector<double> green;  // s, per arm in phase order
  double yellow = 3.0;
  double all_red = 1.5;
  double offset = 0.0;

  double Cycle() const;
  TrafficLightState StateOf(int arm, double t) const;
  // Start time (>= t) of arm's next green, or t itself when green at t.
  double NextGreen(int arm, double t) const;
};

struct IntersectionOptions {
  int arms = 4;  // 4 = four-way, 3 = T (the arm at 270 degrees is missing)
  std::vector<int> lanes_in = {2, 2, 2, 2};
  std::vector<int> lanes_out = {2, 2, 2, 2};
  double lane_width = 3.5;
  double arm_length = 160.0;
  double speed_limit = 13.9;
  double rotation = 0.0;  // rad
  bool crosswalks = true;
  bool walkways = true;
  // Smallest centreline radius of a right turn (m); it sets the core's size. nuPlan's LQR tracker
  // lags tighter turns, and at the 5 to 10 m of a tight core most val right-turn experts left the
  // road once tracked in closed loop (docs/benchmark.md, "Intersections the tracker can drive").
  // With unequal lane counts in and out the turn comes out up to 12 % tighter.
  double min_turn_radius = 15.0;

  template <typename V>
  void Visit(V& v) {
    v("arms", arms, "4 = four-way, 3 = T intersection");
    v("lanes_in", lanes_in, "incoming lanes per arm");
    v("lanes_out", lanes_out, "outgoing lanes per arm");
    v("lane_width", lane_width, "lane width (m)");
    v("arm_length", arm_length, "length of each arm (m)");
    v("speed_limit", speed_limit, "speed limit (m/s)");
    v("rotation", rotation, "rotation of the whole layout (rad)");
    v("crosswalks", crosswalks, "crosswalks on every arm");
    v("walkways", walkways, "walkways along every arm");
    v("min_turn_radius", min_turn_radius, "smallest right-turn centreline radius (m)");
  }
  bool IsValid(std::string* error) const;
};

enum class Turn { kStraight, kLeft, kRight };
const char* TurnToString(Turn turn);

// A way for pedestrians across the road: from one curb (on a walkway) to the other.
struct Crossing {
  Vec2 from = Vec2::Zero();
  Vec2 to = Vec2::Zero();
  int crosswalk_id = -1;  // -1: no crosswalk (jaywalking)
};

struct RoadLayout {
  Map map;
  bool is_intersection = false;
  double speed_limit = 0.0;
  double lane_width = 3.5;
  // Road layouts: lane ids per section, index 0 next to the centre line.
  std::vector<std::vector<int>> forward;
  std::vector<std::vector<int>> backward;
  std::vector<double> section_begin;  // arc length where each section starts
  std::vector<Vec2> reference;        // reference line samples every 0.5 m
  std::vector<double> reference_heading;
  std::vector<int> dead_end_lanes;  // lanes that end in a taper (lane drop)
  std::vector<Polygon> bays;        // parking bays / shoulders where vehicles may stand
  std::vector<Crossing> crossings;
  // Intersections.
  struct Arm {
    double angle = 0.0;
    std::vector<int> incoming;  // index 0 innermost
    std::vector<int> outgoing;
  };
  struct Movement {
    int from_arm = -1;
    int to_arm = -1;
    int from_lane = -1;
    int to_lane = -1;
    int connector = -1;
    Turn turn = Turn::kStraight;
  };
  std::vector<Arm> arms;
  std::vector<Movement> movements;
  SignalPlan signals;
  double core_radius = 0.0;  // distance from the centre to the stop lines

  // Road layouts: point at arc length s and lateral offset d from the reference line.
  Vec2 RoadPoint(double s, double d) const;
  double RoadHeading(double s) const;
  // Forward (or backward) lanes from `section` to the end along lane index j, following successors.
  std::vector<int> ForwardChain(int section, int j) const;
  std::vector<int> BackwardChain(int section, int j) const;
  const Movement* FindMovement(int from_arm, Turn turn, int from_lane = -1) const;
  // Fills the traffic lights' per-frame states from `signals` (frames of a scenario with
  // `history_frames` history frames at `dt`).
  void FillLightStates(int num_frames, int history_frames, double dt);
};

RoadLayout BuildRoad(const RoadOptions& options);
RoadLayout BuildIntersection(const IntersectionOptions& options, const SignalPlan& signals);

}  // namespace g2dp
