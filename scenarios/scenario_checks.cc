// Checks of generated scenarios (see scenario_checks.h).
#include "scenarios/scenario_checks.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/savitzky_golay.h"

namespace g2dp {
namespace {

struct Aabb {
  double x0, y0, x1, y1;
  bool Near(const Vec2& p, double margin) const {
    return p.x() >= x0 - margin && p.x() <= x1 + margin && p.y() >= y0 - margin &&
           p.y() <= y1 + margin;
  }
};

Aabb BoundsOf(const Polygon& poly) {
  Aabb b{1e18, 1e18, -1e18, -1e18};
  for (const Vec2& p : poly) {
    b.x0 = std::min(b.x0, p.x());
    b.y0 = std::min(b.y0, p.y());
    b.x1 = std::max(b.x1, p.x());
    b.y1 = std::max(b.y1, p.y());
  }
  return b;
}

// Point-in-polygon queries over a polygon set with bounding-box culling.
class PolygonSet {
 public:
  void Add(const Polygon& p) {
    polys_.push_back(&p);
    boxes_.push_back(BoundsOf(p));
  }
  double Distance(const Vec2& p, double margin) const {
    double best = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < polys_.size(); ++i) {
      if (!boxes_[i].Near(p, margin)) continue;
      if (Contains(*polys_[i], p)) return 0.0;
      best = std::min(best, DistanceToPolygon(*polys_[i], p));
    }
    return best;
  }
  bool Inside(const Vec2& p) const {
    for (size_t i = 0; i < polys_.size(); ++i) {
      if (boxes_[i].Near(p, 0.0) && Contains(*polys_[i], p)) return true;
    }
    return false;
  }

 private:
  std::vector<const Polygon*> polys_;
  std::vector<Aabb> boxes_;
};

}  // namespace

ComfortSeries ExpertComfortSeries(const Scenario& sc) {
  ComfortSeries out;
  if (!sc.has_expert_log()) return out;
  const double d = sc.ego_vehicle.rear_axle_to_center();
  std::vector<double> ax, ay, mag, heading;
  for (int k = sc.start_frame(); k <= sc.last_frame(); ++k) {
    const EgoState& e = sc.expert_log[k];
    const double w = e.yaw_rate;
    ax.push_back(e.ax + d * w * w + d * e.yaw_acceleration);
    ay.push_back(e.ay);
    mag.push_back(std::hypot(e.ax, e.ay));
    heading.push_back(heading.empty()
                          ? e.pose.heading
                          : heading.back() +
                                WrapAngle(e.pose.heading - sc.expert_log[k - 1].pose.heading));
  }
  const double dt = sc.dt;
  out.lon_accel = SavitzkyGolayFilter(ax, 8, 2, 0, 1.0);
  out.lat_accel = SavitzkyGolayFilter(ay, 8, 2, 0, 1.0);
  out.lon_jerk = SavitzkyGolayFilter(out.lon_accel, 15, 2, 1, dt);
  out.jerk = SavitzkyGolayFilter(SavitzkyGolayFilter(mag, 8, 2, 0, 1.0), 15, 2, 1, dt);
  out.yaw_rate = SavitzkyGolayFilter(heading, 5, 2, 1, dt);
  out.yaw_accel = SavitzkyGolayFilter(heading, 5, 3, 2, dt);
  return out;
}

std::string ComfortViolation(const ComfortSeries& s) {
  struct Bound {
    const char* name;
    const std::vector<double>* series;
    double lo, hi;
  };
  const Bound bounds[] = {
      {"lon_accel", &s.lon_accel, -4.05, 2.40}, {"lat_accel", &s.lat_accel, -4.89, 4.89},
      {"lon_jerk", &s.lon_jerk, -4.13, 4.13},   {"jerk", &s.jerk, -8.37, 8.37},
      {"yaw_rate", &s.yaw_rate, -0.95, 0.95},   {"yaw_accel", &s.yaw_accel, -1.93, 1.93}};
  for (const Bound& b : bounds) {
    for (size_t i = 0; i < b.series->size(); ++i) {
      const double v = (*b.series)[i];
      if (!(v > b.lo && v < b.hi)) {
        return std::string(b.name) + " " + std::to_string(v) + " at sample " + std::to_string(i);
      }
    }
  }
  return "";
}

OrientedBox EgoBoxAt(const Scenario& sc, int frame) {
  return sc.ego_vehicle.BoxAt(sc.expert_log[frame].pose);
}

std::vector<std::string> RedLightViolations(const Scenario& sc) {
  std::vector<std::string> out;
  struct Mover {
    int id;
    std::vector<Vec2> front;
    std::vector<double> heading;
    std::vector<bool> valid;
  };
  std::vector<Mover> movers;
  for (const Agent& a : sc.agents) {
    if (a.type != AgentType::kVehicle && a.type != AgentType::kBicycle) continue;
    Mover m{a.id, {}, {}, {}};
    for (const AgentState& st : a.states) {
      m.front.push_back(st.position() +
                        0.5 * a.length * Vec2(std::cos(st.heading), std::sin(st.heading)));
      m.heading.push_back(st.heading);
      m.valid.push_back(st.valid);
    }
    movers.push_back(std::move(m));
  }
  if (sc.has_expert_log()) {
    Mover m{-1, {}, {}, {}};
    for (const EgoState& e : sc.expert_log) {
      m.front.push_back(AdvanceAlongHeading(e.pose, sc.ego_vehicle.front_length).position());
      m.heading.push_back(e.pose.heading);
      m.valid.push_back(true);
    }
    movers.push_back(std::move(m));
  }
  for (const TrafficLight& light : sc.map.traffic_lights) {
    const Vec2 u(std::cos(light.stop_line_heading), std::sin(light.stop_line_heading));
    const Vec2 n(-u.y(), u.x());
    for (const Mover& m : movers) {
      for (size_t k = 1; k < m.front.size() && k < light.states.size(); ++k) {
        if (!m.valid[k] || !m.valid[k - 1] || light.states[k] != TrafficLightState::kRed) continue;
        if (std::abs(WrapAngle(m.heading[k] - light.stop_line_heading)) > 0.6) continue;
        const double x0 = (m.front[k - 1] - light.stop_line_center).dot(u);
        const double x1 = (m.front[k] - light.stop_line_center).dot(u);
        const double y1 = (m.front[k] - light.stop_line_center).dot(n);
        if (std::abs(y1) < 1.6 && x0 < 0.0 && x1 >= 0.0) {
          out.push_back("agent " + std::to_string(m.id) + " frame " + std::to_string(k) +
                        " light " + std::to_string(light.id));
        }
      }
    }
  }
  return out;
}

std::vector<std::string> CheckGeneratedScenario(const Scenario& sc, const CheckOptions& options) {
  std::vector<std::string> problems;
  PolygonSet drivable, walkable;
  for (const Polygon& p : sc.map.drivable_area) {
    drivable.Add(p);
    walkable.Add(p);
  }
  for (const Walkway& w : sc.map.walkways) walkable.Add(w.polygon);
  for (const Crosswalk& c : sc.map.crosswalks) walkable.Add(c.polygon);
  const bool has_ego = sc.has_expert_log();
  for (int k = 0; k < sc.num_frames; ++k) {
    std::vector<OrientedBox> boxes;
    std::vector<int> ids;
    std::vector<AgentType> types;
    for (const Agent& a : sc.agents) {
      if (!a.ValidAt(k)) continue;
      boxes.push_back(a.BoxAt(k));
      ids.push_back(a.id);
      types.push_back(a.type);
    }
    if (has_ego) {
      boxes.push_back(EgoBoxAt(sc, k));
      ids.push_back(-1);
      types.push_back(AgentType::kVehicle);
    }
    for (size_t i = 0; i < boxes.size(); ++i) {
      for (size_t j = i + 1; j < boxes.size(); ++j) {
        if (types[i] == AgentType::kPedestrian && types[j] == AgentType::kPedestrian) continue;
        if (options.ego_may_collide && (ids[i] == -1 || ids[j] == -1)) continue;
        const double reach = 0.5 * (std::hypot(boxes[i].length, boxes[i].width) +
                                    std::hypot(boxes[j].length, boxes[j].width));
        if ((boxes[i].center - boxes[j].center).norm() > reach) continue;
        if (SignedDistance(boxes[i], boxes[j]) < 0.0) {
          problems.push_back("frame " + std::to_string(k) + ": " +
                             (ids[i] < 0 ? std::string("ego") : "agent " + std::to_string(ids[i])) +
                             " overlaps " +
                             (ids[j] < 0 ? std::string("ego") : "agent " + std::to_string(ids[j])));
          if (problems.size() > 5) return problems;
        }
      }
    }
    if (k % 5 != 0) continue;
    for (size_t i = 0; i < boxes.size(); ++i) {
      if (ids[i] == -1) {
        for (const Vec2& c : boxes[i].Corners()) {
          if (drivable.Distance(c, 0.3) >= 0.3) {
            problems.push_back("frame " + std::to_string(k) + ": ego corner off the drivable area");
            break;
          }
        }
      } else if (types[i] == AgentType::kVehicle || types[i] == AgentType::kBicycle) {
        if (!drivable.Inside(boxes[i].center)) {
          problems.push_back("frame " + std::to_string(k) + ": agent " + std::to_string(ids[i]) +
                             " off the drivable area");
        }
      } else if (types[i] == AgentType::kPedestrian) {
        if (!walkable.Inside(boxes[i].center)) {
          problems.push_back("frame " + std::to_string(k) + ": pedestrian " +
                             std::to_string(ids[i]) + " off walkways, crosswalks and road");
        }
      }
      if (problems.size() > 5) return problems;
    }
  }
  for (const std::string& v : RedLightViolations(sc)) problems.push_back("red light: " + v);
  return problems;
}

EgoPathFrame::EgoPathFrame(const Scenario& sc) : scenario_(sc) {
  std::vector<Vec2> pts;
  ego_s_.assign(sc.num_frames, 0.0);
  for (int k = 0; k < static_cast<int>(sc.expert_log.size()); ++k) {
    const Vec2 p = sc.expert_log[k].pose.position();
    if (k > 0) ego_s_[k] = ego_s_[k - 1] + (p - pts.back()).norm();
    pts.push_back(p);
  }
  if (!sc.expert_log.empty()) {
    const Pose2 last = sc.expert_log.back().pose;
    pts.push_back(AdvanceAlongHeading(last, 80.0).position());
  }
  // Drop near-duplicates (stationary frames); arc lengths stay consistent with ego_s_.
  std::vector<Vec2> clean;
  for (const Vec2& p : pts) {
    if (clean.empty() || (p - clean.back()).norm() > 1e-9) clean.push_back(p);
  }
  if (clean.size() == 1) clean.push_back(clean[0] + Vec2(1e-3, 0.0));
  path_ = Polyline(clean);
}

void EgoPathFrame::Project(const Vec2& p, double* s, double* d) const {
  const PolylineProjection proj = path_.Project(p);
  *s = proj.arc_length;
  *d = proj.lateral_offset;
}

double EgoPathFrame::GapAhead(const Agent& agent, int frame, double lateral) const {
  if (!agent.ValidAt(frame)) return -1e9;
  double s = 0.0, d = 0.0;
  Project(agent.states[frame].position(), &s, &d);
  if (std::abs(d) > lateral || s <= ego_s_[frame]) return -1e9;
  return s - ego_s_[frame] - scenario_.ego_vehicle.front_length - 0.5 * agent.length;
}

}  // namespace g2dp
