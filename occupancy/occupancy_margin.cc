// Safety margin around occupancy (see occupancy_margin.h).
#include "occupancy/occupancy_margin.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace g2dp {
namespace {

// One raster pass over a slice: f(i, j) = max(f(i, j), f(i + di, j + dj) - w) over the four
// neighbours (di, dj) of `steps`, visited in the order that makes them already final.
void Pass(float* slice, int nx, int ny, bool forward, float axial, float diagonal) {
  const int dir = forward ? 1 : -1;
  const int j0 = forward ? 0 : ny - 1, j1 = forward ? ny : -1;
  const int i0 = forward ? 0 : nx - 1, i1 = forward ? nx : -1;
  for (int j = j0; j != j1; j += dir) {
    float* row = slice + static_cast<long>(j) * nx;
    const float* prev =
        (j - dir >= 0 && j - dir < ny) ? row - static_cast<long>(dir) * nx : nullptr;
    for (int i = i0; i != i1; i += dir) {
      float v = row[i];
      const int back = i - dir;  // the neighbour already visited in this row
      const bool has_back = back >= 0 && back < nx;
      const bool has_ahead = i + dir >= 0 && i + dir < nx;
      if (has_back) v = std::max(v, row[back] - axial);
      if (prev) {
        v = std::max(v, prev[i] - axial);
        if (has_back) v = std::max(v, prev[back] - diagonal);
        if (has_ahead) v = std::max(v, prev[i + dir] - diagonal);
      }
      row[i] = v;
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
