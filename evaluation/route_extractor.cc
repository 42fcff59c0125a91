// Route extraction and progress along a roadblock route (see route_extractor.h).
#include "evaluation/route_extractor.h"

#include <algorithm>

namespace g2dp {
namespace {

constexpr double kAntiFlickerDistance = 5.0;  // m

bool HasId(const std::vector<int>& list, int value) {
  return std::find(list.begin(), list.end(), value) != list.end();
}

// get_route_obj_with_candidates: the objects of `candidates` containing p, else (when there is
// exactly one candidate) its outgoing edges containing p. Empty when neither holds.
void WithCandidates(const MapIndex& map, const std::vector<int>& candidates, const Vec2& p,
                    std::vector<int>* out) {
  out->clear();
  for (int index : candidates) {
    if (map.LaneContains(index, p)) out->push_back(index);
  }
  if (out->empty() && candidates.size() == 1) {
    for (int index : map.lane(candidates[0]).outgoing) {
      if (map.LaneContains(index, p)) out->push_back(index);
    }
  }
}

// Appends the ids of `objects` that `list` does not hold yet (nuPlan's id-deduplicated +=).
void AppendNew(const std::vector<int>& objects, std::vector<int>* list) {
  for (int o : objects) {
    if (!HasId(*list, o)) list->push_back(o);
  }
}

bool IsSubset(const std::vector<int>& small, const std::vector<int>& large) {
  for (int v : small) {
    if (!HasId(large, v)) return false;
  }
  return true;
}

// Intersection of two sorted-free id lists.
std::vector<int> Common(const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<int> out;
  for (int v : a) {
    if (HasId(b, v) && !HasId(out, v)) out.push_back(v);
  }
  return out;
}

std::vector<int> WithEdges(const MapIndex& map, const std::vector<int>& objects, bool outgoing) {
  std::vector<int> out = objects;
  for (int o : objects) {
    for (int e : outgoing ? map.lane(o).outgoing : map.lane(o).incoming) {
      if (!HasId(out, e)) out.push_back(e);
    }
  }
  return out;
}

double ProjectArc(const MapIndex& map, int lane, const Vec2& p) {
  return map.lane(lane).lane->centerline.Project(p).arc_length;
}

const Vec2& FirstPoint(const MapIndex& map, int lane) {
  return map.lane(lane).lane->centerline.points().front();
}
const Vec2& LastPoint(const MapIndex& map, int lane) {
  return map.lane(lane).lane->centerline.points().back();
}

// The anti-flicker condition of get_route after a fresh map search: the previous entry holds lane
// connectors and the new one holds connectors too, or is empty inside an intersection.
bool AntiFlickerApplies(const MapIndex& map, const std::vector<int>& previous,
                        const std::vector<int>& current, const Vec2& p) {
  if (previous.empty() || !map.lane(previous[0]).is_connector) return false;
  if (!current.empty()) return map.lane(current[0]).is_connector;
  return map.InIntersection(p);
}

}  // namespace

RouteObjects RemoveExtraLaneConnectors(const MapIndex& map, RouteObjects route) {
  for (int i = static_cast<int>(route.size()) - 2; i >= 0; --i) {
    // nuPlan tests and trims the entry as it was before this pass touched it.
    const std::vector<int> original = route[i];
    if (original.size() <= 1) continue;
    const std::vector<int>& next = route[i + 1];  // already trimmed
    if (original.size() > next.size() && IsSubset(next, original)) route[i] = next;
    if (next.empty() || map.lane(next[0]).is_connector) continue;
    const std::vector<int>& incoming = map.lane(next[0]).incoming;
    std::vector<int> kept;
    for (int c : original) {
      if (HasId(incoming, c)) kept.push_back(c);
    }
    if (!kept.empty()) route[i] = kept;
  }
  return route;
}

RouteObjects ExtractCenterRoute(const MapIndex& map, const std::vector<Vec2>& points) {
  RouteObjects route;
  route.reserve(points.size());
  std::vector<int> current;
  for (size_t ind = 0; ind < points.size(); ++ind) {
    const Vec2& p = points[ind];
    if (!route.empty()) WithCandidates(map, route.back(), p, &current);
    if (route.empty() || current.empty()) {
      map.RouteObjectsAt(p, &current);
      if (ind > 1 && AntiFlickerApplies(map, route.back(), current, p)) {
        std::vector<int> proximal;
        for (int c : route.back()) {
          if (map.DistanceToLane(c, p) < kAntiFlickerDistance) proximal.push_back(c);
        }
        if (!proximal.empty()) current = proximal;
      }
    }
    route.push_back(current);
  }
  return RemoveExtraLaneConnectors(map, std::move(route));
}

std::vector<std::array<std::vector<int>, 4>> ExtractCornerRoutes(
    const MapIndex& map, const std::vector<std::array<Vec2, 4>>& corners) {
  std::vector<std::array<std::vector<int>, 4>> out(corners.size());
  std::vector<int> candidates;
  std::vector<int> next_candidates;
  for (size_t ind = 0; ind < corners.size(); ++ind) {
    next_candidates.clear();
    for (int c = 0; c < 4; ++c) {
      std::vector<int>& objects = out[ind][c];
      if (!candidates.empty()) WithCandidates(map, candidates, corners[ind][c], &objects);
      if (objects.empty()) {
        map.RouteObjectsAt(corners[ind][c], &objects);
        // nuPlan's quirk: the seeding it means for the first pose happens at index 1.
        if (ind == 1) AppendNew(objects, &candidates);
      }
      AppendNew(objects, &next_candidates);
    }
    candidates.swap(next_candidates);
  }
  return out;
}

bool CornersInCommonOrConnected(const MapIndex& map,
                                const std::array<std::vector<int>, 4>& corners) {
  int empty = 0;
  for (const auto& c : corners) empty += c.empty() ? 1 : 0;
  if (empty > 0) return false;  // all empty: the empty set; some empty: None
  const std::vector<int>& fl = corners[0];
  const std::vector<int>& rl = corners[1];
  const std::vector<int>& rr = corners[2];
  const std::vector<int>& fr = corners[3];
  if (!Common(Common(fl, rl), Common(rr, fr)).empty()) return true;
  const bool rear_connected = !Common(rl, rr).empty() ||
                              !Common(rl, WithEdges(map, rr, true)).empty() ||
                              !Common(rr, WithEdges(map, rl, true)).empty();
  if (!rear_connected) return false;
  const std::vector<int> front_left_rear_right =
      Common(WithEdges(map, fl, false), WithEdges(map, rr, true));
  const std::vector<int> front_right_rear_left =
      Common(WithEdges(map, fr, false), WithEdges(map, rl, true));
  // get_connecting_route_object: the objects passing both checks (A intersect B), not A and B
  // each non-empty.
  return !Common(front_left_rear_right, front_right_rear_left).empty();
}

RouteRoadblocks BuildRouteRoadblocks(const MapIndex& map, const RouteObjects& center_route) {
  std::vector<const std::vector<int>*> simplified;
  for (const std::vector<int>& entry : center_route) {
    if (entry.empty()) continue;
    if (!simplified.empty() && !Common(entry, *simplified.back()).empty()) continue;
    simplified.push_back(&entry);
  }
  RouteRoadblocks route;
  for (const std::vector<int>* entry : simplified) {
    const int lane = (*entry)[0];
    const int roadblock = map.lane(lane).roadblock;
    if (!route.empty() && route.back().roadblock == roadblock) continue;
    route.push_back({roadblock, lane});
  }
  return route;
}

std::vector<double> ProgressAlongRoadblocks(const MapIndex& map, const RouteRoadblocks& route,
                                            const std::vector<Vec2>& points) {
  std::vector<double> progress(points.size(), 0.0);
  if (route.empty() || points.empty()) return progress;
  size_t curr = 0;
  double d_prev = ProjectArc(map, route[0].baseline_lane, points[0]);
  for (size_t i = 1; i < points.size(); ++i) {
    const Vec2& p = points[i];
    if (map.RoadblockContains(route[curr].roadblock, p)) {
      const double d = ProjectArc(map, route[curr].baseline_lane, p);
      progress[i] = d - d_prev;
      d_prev = d;
      continue;
    }
    double skipped = 0.0;
    size_t previous = curr;
    for (size_t next = curr + 1; next < route.size(); ++next) {
      const int next_lane = route[next].baseline_lane;
      if (map.RoadblockContains(route[next].roadblock, p)) {
        const int curr_lane = route[curr].baseline_lane;
        const double d = ProjectArc(map, next_lane, p);
        progress[i] = (map.lane(curr_lane).lane->centerline.length() - d_prev) +
                      (d - ProjectArc(map, next_lane, LastPoint(map, curr_lane))) + skipped;
        curr = next;
        d_prev = d;
        break;
      }
      if (next + 1 >= route.size()) break;  // no successor: progress 0, curr unchanged
      const int following = route[next + 1].baseline_lane;
      skipped += ProjectArc(map, next_lane, FirstPoint(map, following)) -
                 ProjectArc(map, next_lane, LastPoint(map, route[previous].baseline_lane));
      previous = next;
    }
  }
  return progress;
}

}  // namespace g2dp
