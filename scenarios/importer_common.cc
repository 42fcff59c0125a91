// Shared importer helpers (see importer_common.h).
#include "scenarios/importer_common.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <queue>

#include "scenarios/validation.h"

namespace g2dp {
namespace {

std::vector<Vec2> ResampleTo(const std::vector<Vec2>& points, int count) {
  const Polyline line(points);
  if (line.empty()) return std::vector<Vec2>(count, points.front());
  return line.Resample(count);
}

// ": a 3, b 1" for {a: 3, b: 1}; "" when empty.
std::string CountsText(const std::map<std::string, int>& counts) {
  std::string out;
  for (const auto& [reason, n] : counts) {
    out += (out.empty() ? ": " : ", ") + reason + " " + std::to_string(n);
  }
  return out;
}

// The reason class of a filtered scenario.
std::string ReasonClass(const ScenarioProblem& p) {
  if (p.kind == ProblemKind::kOverlap) return "ego overlaps an agent";
  if (p.kind == ProblemKind::kOffRoad) return "ego off the drivable area";
  return "no usable route";
}

}  // namespace

void ImportReport::Merge(const ImportReport& other) {
  files_read += other.files_read;
  scenarios_kept += other.scenarios_kept;
  scenarios_filtered += other.scenarios_filtered;
  file_errors.insert(file_errors.end(), other.file_errors.begin(), other.file_errors.end());
  filtered.insert(filtered.end(), other.filtered.begin(), other.filtered.end());
  warnings.insert(warnings.end(), other.warnings.begin(), other.warnings.end());
  for (const auto& [reason, n] : other.filtered_by_reason) filtered_by_reason[reason] += n;
  for (const auto& [reason, n] : other.windows_skipped) windows_skipped[reason] += n;
}

std::string ImportReport::Summary() const {
  std::string out = std::to_string(files_read) + " files read, " + std::to_string(scenarios_kept) +
                    " scenarios kept, " + std::to_string(scenarios_filtered) +
                    " filtered (invalid initial state" + CountsText(filtered_by_reason) + "), " +
                    std::to_string(file_errors.size()) + " files failed; " +
                    std::to_string(scenarios_made()) + " windows made";
  int skipped = 0;
  for (const auto& [reason, n] : windows_skipped) skipped += n;
  if (skipped > 0) {
    out += ", " + std::to_string(skipped) + " candidate windows skipped (" +
           CountsText(windows_skipped).substr(2) + ")";
  }
  if (!warnings.empty()) out += ", " + std::to_string(warnings.size()) + " warnings";
  return out;
}

void AddWarnings(const std::vector<std::string>& warnings, ImportReport* report) {
  for (const std::string& w : warnings) {
    if (report != nullptr) {
      report->warnings.push_back(w);
    } else {
      std::cerr << "warning: " << w << "\n";
    }
  }
}

bool LaneFromBounds(int id, std::vector<Vec2> left, std::vector<Vec2> right, Lane* lane) {
  if (left.size() < 2 || right.size() < 2) return false;
  if (left.size() != right.size()) {
    const int count = static_cast<int>(std::max(left.size(), right.size()));
    left = ResampleTo(left, count);
    right = ResampleTo(right, count);
  }
  std::vector<Vec2> center;
  double width = 0.0;
  for (size_t i = 0; i < left.size(); ++i) {
    center.push_back(0.5 * (left[i] + right[i]));
    width += (left[i] - right[i]).norm();
  }
  Polyline centerline(std::move(center));
  if (centerline.empty()) return false;
  lane->id = id;
  lane->centerline = std::move(centerline);
  lane->left_boundary = std::move(left);
  lane->right_boundary = std::move(right);
  lane->width = std::max(0.5, width / lane->left_boundary.size());
  return true;
}

void AssignRoadblocks(Map* map) {
  map->BuildIndex();
  std::map<int, int> group;  // lane id -> roadblock id
  for (const Lane& lane : map->lanes) {
    if (group.count(lane.id)) continue;
    std::vector<int> members;
    std::vector<int> stack = {lane.id};
    while (!stack.empty()) {
      const int id = stack.back();
      stack.pop_back();
      const Lane* l = map->FindLane(id);
      if (l == nullptr || group.count(id)) continue;
      group[id] = -1;
      members.push_back(id);
      for (int next : {l->left_neighbor, l->right_neighbor}) {
        if (next != -1) stack.push_back(next);
      }
    }
    const int block = *std::min_element(members.begin(), members.end());
    for (int id : members) group[id] = block;
  }
  for (Lane& lane : map->lanes) lane.roadblock_id = group[lane.id];
}

void SetDrivableAreaFromLanes(Map* map) {
  map->drivable_area.clear();
  for (const Lane& lane : map->lanes) map->drivable_area.push_back(lane.AsPolygon());
}

std::vector<int> FindRoute(const Map& map, int start, const std::set<int>& goals,
                           double lane_change_cost_m) {
  if (map.FindLane(start) == nullptr || goals.empty()) return {};
  std::map<int, double> cost;
  std::map<int, int> parent;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  cost[start] = 0.0;
  open.push({0.0, start});
  while (!open.empty()) {
    const auto [c, id] = open.top();
    open.pop();
    if (c > cost[id]) continue;
    if (goals.count(id)) {
      std::vector<int> route = {id};
      while (route.back() != start) route.push_back(parent[route.back()]);
      std::reverse(route.begin(), route.end());
      return route;
    }
    const Lane* lane = map.FindLane(id);
    auto relax = [&](int next, double step) {
      if (next == -1 || map.FindLane(next) == nullptr) return;
      const auto it = cost.find(next);
      if (it == cost.end() || c + step < it->second) {
        cost[next] = c + step;
        parent[next] = id;
        open.push({c + step, next});
      }
    };
    for (int next : lane->successors) relax(next, lane->centerline.length());
    relax(lane->left_neighbor, lane_change_cost_m);
    relax(lane->right_neighbor, lane_change_cost_m);
  }
  return {};
}

std::set<int> RoadblockLanes(const Map& map, const std::set<int>& lanes) {
  std::set<int> blocks;
  for (int id : lanes) {
    if (const Lane* lane = map.FindLane(id)) blocks.insert(lane->roadblock_id);
  }
  std::set<int> out = lanes;
  for (const Lane& lane : map.lanes) {
    if (blocks.count(lane.roadblock_id)) out.insert(lane.id);
  }
  return out;
}

int CountLaneChanges(const Map& map, const std::vector<int>& route) {
  int changes = 0;
  for (size_t i = 1; i < route.size(); ++i) {
    const Lane* lane = map.FindLane(route[i - 1]);
    changes +=
        lane != nullptr && (lane->left_neighbor == route[i] || lane->right_neighbor == route[i]);
  }
  return changes;
}

std::vector<int> FollowLanes(const Map& map, int start, double min_length_m) {
  std::vector<int> route;
  const Lane* lane = map.FindLane(start);
  double length = 0.0;
  while (lane != nullptr && std::find(route.begin(), route.end(), lane->id) == route.end()) {
    route.push_back(lane->id);
    length += lane->centerline.length();
    if (length >= min_length_m) break;
    const double end_heading = lane->centerline.HeadingAt(lane->centerline.length());
    const Lane* best = nullptr;
    double best_turn = std::numeric_limits<double>::infinity();
    for (int id : lane->successors) {
      const Lane* next = map.FindLane(id);
      if (next == nullptr || next->centerline.empty()) continue;
      const double turn = std::abs(WrapAngle(next->centerline.HeadingAt(0.0) - end_heading));
      if (turn < best_turn) {
        best_turn = turn;
        best = next;
      }
    }
    lane = best;
  }
  return route;
}

int LaneForPose(const Map& map, const Pose2& pose, double max_distance) {
  int best = -1;
  double best_turn = std::numeric_limits<double>::infinity();
  for (int id : map.LanesContaining(pose.position())) {
    const Lane* lane = map.FindLane(id);
    const double s = lane->centerline.Project(pose.position()).arc_length;
    const double turn = std::abs(WrapAngle(lane->centerline.HeadingAt(s) - pose.heading));
    if (turn < best_turn) {
      best_turn = turn;
      best = id;
    }
  }
  if (best != -1 && best_turn < kPi / 2) return best;
  return map.NearestLane(pose.position(), pose.heading, max_distance);
}

bool KeepImportedScenario(const Scenario& scenario, ImportReport* report) {
  const OrientedBox box = scenario.ego_vehicle.BoxAt(scenario.ego_initial.pose);
  double outside = 0.0;
  for (const Vec2& corner : box.Corners()) {
    outside = std::max(outside, scenario.map.DistanceToDrivableArea(corner));
  }
  if (outside >= kMaxStartCornerOutside) {
    ++report->scenarios_filtered;
    ++report->filtered_by_reason["ego box off the drivable area"];
    report->filtered.push_back(scenario.id + ": an ego box corner is " + std::to_string(outside) +
                               " m outside the drivable area at the start");
    return false;
  }
  if (scenario.ego_initial.vx < kMinStartSpeed) {
    ++report->scenarios_filtered;
    ++report->filtered_by_reason["ego starts backwards"];
    report->filtered.push_back(scenario.id + ": the ego starts at " +
                               std::to_string(scenario.ego_initial.vx) + " m/s (backwards)");
    return false;
  }
  for (const ScenarioProblem& p : FindScenarioProblems(scenario)) {
    const bool ego_state =
        p.involves_ego && (p.kind == ProblemKind::kOverlap || p.kind == ProblemKind::kOffRoad);
    if (ego_state || p.kind == ProblemKind::kRoute) {
      ++report->scenarios_filtered;
      ++report->filtered_by_reason[ReasonClass(p)];
      report->filtered.push_back(scenario.id + ": " + p.message);
      return false;
    }
  }
  ++report->scenarios_kept;
  return true;
}

int LineOfOffset(const std::string& text, std::ptrdiff_t offset) {
  const std::ptrdiff_t end = std::clamp<std::ptrdiff_t>(offset, 0, text.size());
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + end, '\n'));
}

}  // namespace g2dp
