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

// get_route: per point, the previous objects that still contain it, else the outgoing edges of a
// single previous object, else the map search (one lane, else all connectors); the anti-flicker
// rule for connectors (kept when within 5 m) from the third point on; then the backward pass that
// trims multi-connector entries to the next entry (if a subset) or to incoming edges of the next.
RouteObjects ExtractCenterRoute(const MapIndex& map, const std::vector<Vec2>& points);

// The same candidate logic for each of the 4 box corners (FL, RL, RR, FR); the candidates of a
// step are the union of all corners' objects of the previous step. corners[i][c] = objects.
std::vector<std::array<std::vector<int>, 4>> ExtractCornerRoutes(
    const MapIndex& map, const std::vector<std::array<Vec2, 4>>& corners);

// common_or_connected for one sample: true when the result is a non-empty set, i.e. all four
// corners share an object, or the rear corners are in one object (or one's outgoing edges) and FL
// (or its incoming) shares with RR (or its outgoing) and FR likewise with RL.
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
