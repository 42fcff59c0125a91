// Safety margin around occupancy (see occupancy_margin.h).
#include "occupancy/occupancy_margin.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace g2dp {
namespace {

// One raster pass over a slice: f(i, j) = max(f(i, j), f(i + di, j + dj) - w) over the four
// neighbours (di, dj) visited before (i, j) in the pass's order, so that they are already final.
// Each row takes the three neighbours of the row before it first (independent per cell, so the
// loop vectorises), then its own previous cell in one sequential scan; max is associative, so this
// equals visiting the four together.
void Pass(float* slice, int nx, int ny, bool forward, float axial, float diagonal) {
  const int dir = forward ? 1 : -1;
  const int j0 = forward ? 0 : ny - 1, j1 = forward ? ny : -1;
  for (int j = j0; j != j1; j += dir) {
    float* row = slice + static_cast<long>(j) * nx;
    if (j != j0) {
      const float* prev = row - static_cast<long>(dir) * nx;
      for (int i : {0, nx - 1}) row[i] = std::max(row[i], prev[i] - axial);
      if (nx > 1) {
        row[0] = std::max(row[0], prev[1] - diagonal);
        row[nx - 1] = std::max(row[nx - 1], prev[nx - 2] - diagonal);
      }
      for (int i = 1; i + 1 < nx; ++i) {
        row[i] =
            std::max({row[i], prev[i] - axial, prev[i - 1] - diagonal, prev[i + 1] - diagonal});
      }
    }
    if (forward) {
      for (int i = 1; i < nx; ++i) row[i] = std::max(row[i], row[i - 1] - axial);
    } else {
      for (int i = nx - 2; i >= 0; --i) row[i] = std::max(row[i], row[i + 1] - axial);
    }
  }
}

}  // namespace

void ApplyOccupancyMargin(const GridSpec& spec, int num_slices, double margin,
                          std::vector<float>* occupancy) {
  const long cells = static_cast<long>(spec.cells());
  if (static_cast<long>(occupancy->size()) != cells * num_slices) {
    throw std::invalid_argument("ApplyOccupancyMargin: occupancy holds " +
                                std::to_string(occupancy->size()) + " values, expected " +
                                std::to_string(cells * num_slices));
  }
  if (!(margin > 0.0)) return;
  const float axial = static_cast<float>(spec.resolution / margin);
  const float diagonal = static_cast<float>(std::sqrt(2.0) * spec.resolution / margin);
  for (int t = 0; t < num_slices; ++t) {
    float* slice = occupancy->data() + t * cells;
    Pass(slice, spec.size_x, spec.size_y, true, axial, diagonal);
    Pass(slice, spec.size_x, spec.size_y, false, axial, diagonal);
  }
}

}  // namespace g2dp
