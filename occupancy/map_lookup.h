// Small map queries the occupancy layer needs: lane lookup that also works before
// Map::BuildIndex() ran, and the route's centreline as one polyline.
#pragma once

#include "core/map.h"
#include "core/scenario.h"

namespace g2dp {

// Map::FindLane, falling back to a linear search when the index is missing or stale.
const Lane* FindLaneById(const Map& map, int id);

// The centrelines of the route's lanes, in route order, joined into one polyline (a point shared
// by consecutive lanes appears once). Unknown lane ids are skipped.
Polyline RouteCenterline(const Map& map, const Route& route);

}  // namespace g2dp
