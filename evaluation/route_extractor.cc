// Route extraction and progress along a roadblock route (see route_extractor.h).
#include "evaluation/route_extractor.h"

#include <algorithm>

namespace g2dp {
namespace {

constexpr double kAntiFlickerDistance = 5.0;  // m

bool HasId(const std::vector<int>& list, int value) {
  return std::find(list.begin(), list.end(), value) != list.end();
}

// Candidate logic shared by the centre and corner routes: objects of `previous` containing p,
// else the outgoing edges of a single previous object, else the map search.
void CandidateObjects(const MapIndex& map, const std::vector<int>& previous, const Vec2& p,
                      std::vector<int>* out) {
  out->clear();
  for (int index : previous) {
    if (map.LaneContains(index, p)) out->push_back(index);
  }
  if (out->empty() && previous.size() == 1) {
    for (int index : map.lane(previous[0]).outgoing) {
      if (map.LaneContains(index, p)) out->push_back(index);
    }
  }
  if (out->empty()) map.RouteObjectsAt(p, out);
}

bool IsSubset(const std::vector<int>& small, const std::vector<int>& large) {
  for (int v : small) {
    if (!HasId(large, v)) return false;
  }
  return true;
}

void RemoveExtraLaneConnectors(const MapIndex& map, RouteObjects* route) {
  for (int i = static_cast<int>(route->size()) - 2; i >= 0; --i) {
    std::vector<int>& entry = (*route)[i];
    const std::vector<int>& next = (*route)[i + 1];
    if (entry.size() <= 1 || next.empty()) continue;
    if (IsSubset(next, entry)) {
      entry = next;
      continue;
    }
    std::vector<int> kept;
    for (int c : entry) {
      for (int n : next) {
        if (HasId(map.lane(n).incoming, c)) {
          kept.push_back(c);
          break;
        }
      }
    }
    if (!kept.empty()) entry = kept;
  }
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

}  // namespace

RouteObjects ExtractCenterRoute(const MapIndex& map, const std::vector<Vec2>& points) {
  RouteObjects route;
  route.reserve(points.size());
  std::vector<int> current;
  const std::vector<int> none;
  for (size_t ind = 0; ind < points.size(); ++ind) {
    const Vec2& p = points[ind];
    const std::vector<int>& previous = route.empty() ? none : route.back();
    CandidateObjects(map, previous, p, &current);
    if (ind > 1 && !previous.empty() && map.lane(previous[0]).is_connector &&
        ((!current.empty() && map.lane(current[0]).is_connector) ||
         (current.empty() && map.InIntersection(p)))) {
      current.clear();
      for (int c : previous) {
        if (map.DistanceToLane(c, p) < kAntiFlickerDistance) current.push_back(c);
      }
    }
    route.push_back(current);
  }
  RemoveExtraLaneConnectors(map, &route);
  return route;
}

std::vector<std::array<std::vector<int>, 4>> ExtractCornerRoutes(
    const MapIndex& map, const std::vector<std::array<Vec2, 4>>& corners) {
  std::vector<std::array<std::vector<int>, 4>> out(corners.size());
  std::vector<int> candidates;
  for (size_t i = 0; i < corners.size(); ++i) {
    candidates.clear();
    if (i > 0) {
      for (const std::vector<int>& objects : out[i - 1]) {
        for (int o : objects) {
          if (!HasId(candidates, o)) candidates.push_back(o);
        }
      }
    }
    for (int c = 0; c < 4; ++c) CandidateObjects(map, candidates, corners[i][c], &out[i][c]);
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
  const std::vector<int> front_left_right =
      Common(WithEdges(map, fl, false), WithEdges(map, rr, true));
  const std::vector<int> front_right_left =
      Common(WithEdges(map, fr, false), WithEdges(map, rl, true));
  return !front_left_right.empty() && !front_right_left.empty();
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
