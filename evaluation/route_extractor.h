// nuPlan's route machinery (nuplan_metrics.md 2.0 and 2.4): which lanes / connectors the ego
// centre and corners occupy at every sample, whether the ego is "in one lane" (common or connected
// corner route objects), and progress along an expert route as a linked list of roadblocks.
#pragma once

#include <array>
#include <vector>

#include "evaluation/map_index.h"

namespace g2dp {

// Route objects (lane indices into MapIndex) per sample.
using RouteObjects = std::vector<std::vector<int>>;

// nuPlan's get_route. Per point p_i: when the previous entry R_{i-1} is non-empty, the objects of
// R_{i-1} containing p_i, else (|R_{i-1}| = 1) its outgoing edges containing p_i. When that finds
// nothing (or R_{i-1} is empty), the map search (one lane, else all connectors containing p_i);
// after a map search only, from i = 2 on, the anti-flicker rule: when R_{i-1} holds connectors and
// the result holds connectors or is empty inside an intersection, the objects of R_{i-1} within
// 5 m of p_i replace the result if there are any. Then RemoveExtraLaneConnectors.
RouteObjects ExtractCenterRoute(const MapIndex& map, const std::vector<Vec2>& points);

// nuPlan's remove_extra_lane_connectors, from the second-last entry backwards; for an entry E with
// |E| > 1 and the (already trimmed) next entry N:
//   |E| > |N| and N subset of E  ->  E := N   (so E before an empty N becomes empty, cascading);
//   N non-empty and N[0] a lane  ->  E := {e in E : e an incoming edge of N[0]} if that is
//   non-empty (tested on E as it was, and overriding the subset rule).
RouteObjects RemoveExtraLaneConnectors(const MapIndex& map, RouteObjects route);

// nuPlan's extract_corners_route: the candidate logic of get_route (without anti-flicker and the
// backward pass) for each of the 4 box corners (FL, RL, RR, FR); the candidates of a step are the
// union of all corners' objects of the previous step. At step 1 only (nuPlan's quirk) a corner's
// map-search result also joins the candidates of the corners after it. corners[i][c] = objects.
std::vector<std::array<std::vector<int>, 4>> ExtractCornerRoutes(
    const MapIndex& map, const std::vector<std::array<Vec2, 4>>& corners);

// common_or_connected for one sample: true when the result is a non-empty set. With out(S) and
// in(S) the outgoing / incoming edges of the objects of S: all four corners share an object, or the
// rear corners are connected (RL meets RR + out(RR), or RR meets RL + out(RL)) and A intersect B is
// non-empty, A = (FL + in(FL)) intersect (RR + out(RR)), B = (FR + in(FR)) intersect (RL + out(RL))
// (nuPlan's get_connecting_route_object).
bool CornersInCommonOrConnected(const MapIndex& map,
                                const std::array<std::vector<int>, 4>& corners);

// The expert route as roadblock nodes, each with the baseline (lane index) that entered it.
struct RouteRoadblockNode {
  int roadblock = -1;
  int baseline_lane = -1;
};
using RouteRoadblocks = std::vector<RouteRoadblockNode>;  // linked list in order

// Simplifies the centre route (drops entries sharing an id with the previous kept one, skips empty
// ones) and appends a node whenever the first object's roadblock changes.
RouteRoadblocks BuildRouteRoadblocks(const MapIndex& map, const RouteObjects& center_route);

// Per-frame progress along the roadblock list (2.4); progress[0] = 0. Empty list: all zeros.
std::vector<double> ProgressAlongRoadblocks(const MapIndex& map, const RouteRoadblocks& route,
                                            const std::vector<Vec2>& points);

}  // namespace g2dp
