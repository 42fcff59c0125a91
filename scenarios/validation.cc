// Semantic scenario checks (see validation.h).
#include "scenarios/validation.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

namespace g2dp {
namespace {

std::string Fmt(double value) {
  std::ostringstream out;
  out.precision(3);
  out << std::fixed << value;
  return out.str();
}

std::string AgentName(const Agent& agent) {
  return std::string(AgentTypeToString(agent.type)) + " " + std::to_string(agent.id);
}

// Records a problem; it involves the ego when its message starts with "ego".
void Add(std::vector<ScenarioProblem>* out, ProblemKind kind, std::string message) {
  const bool ego = message.rfind("ego", 0) == 0;
  out->push_back(ScenarioProblem{kind, ego, std::move(message)});
}

bool BoxesOverlap(const OrientedBox& a, const OrientedBox& b, double tolerance) {
  const double reach = 0.5 * (std::hypot(a.length, a.width) + std::hypot(b.length, b.width));
  if ((a.center - b.center).norm() > reach) return false;
  return SignedDistance(a, b) < -tolerance;
}

template <typename Area>
bool InAnyArea(const std::vector<Area>& areas, const Vec2& p) {
  return std::any_of(areas.begin(), areas.end(),
                     [&](const Area& area) { return Contains(area.polygon, p); });
}

void CheckOverlaps(const Scenario& s, const ValidationOptions& o,
                   std::vector<ScenarioProblem>* out) {
  const int frame = s.start_frame();
  const OrientedBox ego = s.ego_vehicle.BoxAt(s.ego_initial.pose);
  std::vector<const Agent*> present;
  for (const Agent& agent : s.agents) {
    if (agent.ValidAt(frame)) present.push_back(&agent);
  }
  for (size_t i = 0; i < present.size(); ++i) {
    const OrientedBox box = present[i]->BoxAt(frame);
    if (BoxesOverlap(ego, box, o.overlap_tolerance)) {
      Add(out, ProblemKind::kOverlap,
          "ego overlaps " + AgentName(*present[i]) + " at the start frame");
    }
    for (size_t j = i + 1; j < present.size(); ++j) {
      if (present[i]->type == AgentType::kPedestrian &&
          present[j]->type == AgentType::kPedestrian) {
        continue;
      }
      if (BoxesOverlap(box, present[j]->BoxAt(frame), o.overlap_tolerance)) {
        Add(out, ProblemKind::kOverlap,
            AgentName(*present[i]) + " overlaps " + AgentName(*present[j]) + " at the start frame");
      }
    }
  }
}

void CheckOnRoad(const Scenario& s, std::vector<ScenarioProblem>* out) {
  const Map& map = s.map;
  const int frame = s.start_frame();
  const Vec2 ego = s.ego_vehicle.BoxAt(s.ego_initial.pose).center;
  if (!map.InDrivableArea(ego)) {
    Add(out, ProblemKind::kOffRoad,
        "ego is off the drivable area at the start (" + Fmt(map.DistanceToDrivableArea(ego)) +
            " m away)");
  }
  for (const Agent& agent : s.agents) {
    if (!agent.ValidAt(frame) || agent.type == AgentType::kStaticObject) continue;
    const Vec2 p = agent.states[frame].position();
    if (map.InDrivableArea(p)) continue;
    const bool on_walkway = InAnyArea(map.walkways, p);
    if (agent.type == AgentType::kPedestrian && (on_walkway || InAnyArea(map.crosswalks, p))) {
      continue;
    }
    if (agent.type == AgentType::kBicycle && on_walkway) continue;
    Add(out, ProblemKind::kOffRoad,
        AgentName(agent) + " is off the drivable area at the start (" +
            Fmt(map.DistanceToDrivableArea(p)) + " m away)");
  }
}

bool Connected(const Lane& from, int to) {
  return std::find(from.successors.begin(), from.successors.end(), to) != from.successors.end() ||
         from.left_neighbor == to || from.right_neighbor == to;
}

void CheckRoute(const Scenario& s, const ValidationOptions& o, std::vector<ScenarioProblem>* out) {
  const std::vector<int>& ids = s.route.lane_ids;
  if (ids.empty()) {
    Add(out, ProblemKind::kRoute, "route is empty");
    return;
  }
  std::set<int> seen;
  for (size_t i = 0; i < ids.size(); ++i) {
    const Lane* lane = s.map.FindLane(ids[i]);
    if (lane == nullptr) {
      Add(out, ProblemKind::kRoute, "route lane " + std::to_string(ids[i]) + " is not in the map");
      return;
    }
    if (!seen.insert(ids[i]).second) {
      Add(out, ProblemKind::kRoute, "route names lane " + std::to_string(ids[i]) + " twice");
    }
    if (i > 0 && !Connected(*s.map.FindLane(ids[i - 1]), ids[i])) {
      Add(out, ProblemKind::kRoute,
          "route lanes " + std::to_string(ids[i - 1]) + " -> " + std::to_string(ids[i]) +
              " are not connected (not a successor or neighbour)");
    }
  }
  const Lane* first = s.map.FindLane(ids.front());
  const Vec2 start = s.ego_initial.pose.position();
  const double offset = std::abs(first->centerline.Project(start).lateral_offset);
  if (offset > o.max_start_offset_from_route) {
    Add(out, ProblemKind::kRoute,
        "ego start is " + Fmt(offset) + " m from the first route lane " +
            std::to_string(ids.front()));
  }
}

void CheckExpertLog(const Scenario& s, const ValidationOptions& o,
                    std::vector<ScenarioProblem>* out) {
  if (!s.has_expert_log()) return;
  if (static_cast<int>(s.expert_log.size()) != s.num_frames) {
    Add(out, ProblemKind::kExpertLog,
        "expert log has " + std::to_string(s.expert_log.size()) +
            " states, expected num_frames = " + std::to_string(s.num_frames));
    return;
  }
  const EgoState& start = s.expert_log[s.start_frame()];
  const double gap = (start.pose.position() - s.ego_initial.pose.position()).norm();
  if (gap > o.log_tolerance ||
      std::abs(WrapAngle(start.pose.heading - s.ego_initial.pose.heading)) > o.log_tolerance) {
    Add(out, ProblemKind::kExpertLog,
        "expert log at the start frame differs from ego_initial (" + Fmt(gap) + " m)");
  }
  for (int k = 0; k < s.num_frames; ++k) {
    if (std::abs(s.expert_log[k].time - s.TimeOf(k)) >
        o.log_tolerance + 1e-9 * std::abs(s.TimeOf(k))) {
      Add(out, ProblemKind::kExpertLog,
          "expert log time at frame " + std::to_string(k) + " is " + Fmt(s.expert_log[k].time) +
              " s, expected " + Fmt(s.TimeOf(k)) + " s");
      return;
    }
  }
}

}  // namespace

bool ValidationOptions::IsValid(std::string* error) const {
  if (overlap_tolerance < 0 || max_start_offset_from_route <= 0 || log_tolerance < 0) {
    *error = "tolerances must be non-negative and max_start_offset_from_route positive";
    return false;
  }
  return true;
}

std::vector<std::string> ValidateScenario(const Scenario& scenario,
                                          const ValidationOptions& options) {
  std::vector<std::string> messages;
  for (ScenarioProblem& p : FindScenarioProblems(scenario, options)) {
    messages.push_back(std::move(p.message));
  }
  return messages;
}

std::vector<ScenarioProblem> FindScenarioProblems(const Scenario& scenario,
                                                  const ValidationOptions& options) {
  std::vector<ScenarioProblem> problems;
  if (scenario.num_frames <= scenario.history_frames) {
    Add(&problems, ProblemKind::kExpertLog, "num_frames must exceed history_frames");
    return problems;
  }
  CheckOverlaps(scenario, options, &problems);
  CheckOnRoad(scenario, &problems);
  CheckRoute(scenario, options, &problems);
  CheckExpertLog(scenario, options, &problems);
  return problems;
}

}  // namespace g2dp
