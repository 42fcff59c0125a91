// The grid energy's executable specification: the maths of grid_energy.h evaluated the plain way
// (GridEnergy's first implementation), one CostVolume::Query with value and gradient per lattice
// point and nth_element over all points for the top-K set. Tests and guidance_bench check
// GridEnergy's fast path (no bounds checks inside the grid, strided-maxima top-K pre-selection,
// gradients only for the selected points) against it: values agree to rounding, and gradients
// too wherever the top-K set has no ties at its boundary.
#pragma once

#include <vector>

#include "core/energy.h"
#include "core/geometry.h"
#include "guidance/terms/grid_energy.h"

namespace g2dp {

class CostVolume;

// E(x) = sum_{k >= 1} c_k over the lattice points `lattice` (body frame) with `k` the number of
// points averaged (topk; max uses 1, mean all). Pose costs into *pose_costs (x.size(), index 0
// zero) when not null. Returns false on a non-finite pose or total, as GridEnergy::Evaluate.
bool EvaluateGridEnergyReference(const CostVolume& volume, const std::vector<Vec2>& lattice,
                                 FootprintAggregation aggregation, int k, const Trajectory& x,
                                 double* value, TrajectoryGradient* grad,
                                 std::vector<double>* pose_costs = nullptr);

}  // namespace g2dp
