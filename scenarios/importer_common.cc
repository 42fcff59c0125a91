// Shared importer helpers (see importer_common.h).
#include "scenarios/importer_common.h"

#include <algorithm>
#include <cmath>
#include <functional>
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

}  // namespace

void ImportReport::Merge(const ImportReport& other) {
  files_read += other.files_read;
  scenarios_kept += other.scenarios_kept;
  scenarios_filtered += other.scenarios_filtered;
  file_errors.insert(file_errors.end(), other.file_errors.begin(), other.file_errors.end());
  filtered.insert(filtered.end(), other.filtered.begin(), other.filtered.end());
}

std::string ImportReport::Summary() const {
  return std::to_string(files_read) + " files read, " + std::to_string(scenarios_kept) +
         " scenarios kept, " + std::to_string(scenarios_filtered) +
         " filtered (invalid initial state), " + std::to_string(file_errors.size()) +
         " files failed";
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
  for (const ScenarioProblem& p : FindScenarioProblems(scenario)) {
    const bool ego_state =
        p.involves_ego && (p.kind == ProblemKind::kOverlap || p.kind == ProblemKind::kOffRoad);
    if (ego_state || p.kind == ProblemKind::kRoute) {
      ++report->scenarios_filtered;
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
