// A safety margin with a linear fall-off around predicted occupancy, so that the grid energy's
// gradient reaches further than the cells next to an agent (issue 19: with oracle occupancy psi
// is binary and bilinear reads give a gradient only within one cell of an occupied one).
//
//   O'_tau(c) = max over cells c' of ( O_tau(c') - d(c, c') / margin )_+     (O' >= O)
//
// d is the 8-neighbour chamfer distance (steps of res and sqrt(2) res, within 8 % of the
// Euclidean one). For a binary O this is the truncated distance transform 1 - d_occ / margin:
// 1 on an agent, 0 from `margin` metres away, with slope -1 / margin in between; a grey O keeps
// its peaks and gets the same slope around them. Computed exactly for d by two raster passes per
// slice (forward over the already visited W, SW, S, SE neighbours, then backward over E, NE, N,
// NW), O(cells), in place.
#pragma once

#include <vector>

#include "occupancy/cost_volume.h"

namespace g2dp {

// `occupancy` holds `num_slices` slices of values >= 0 (probabilities) laid out as CostVolume's
// data on `spec`, so O' >= O >= 0 needs no clamp; margin in metres (<= 0: unchanged). Throws
// std::invalid_argument on a size mismatch.
void ApplyOccupancyMargin(const GridSpec& spec, int num_slices, double margin,
                          std::vector<float>* occupancy);

}  // namespace g2dp
