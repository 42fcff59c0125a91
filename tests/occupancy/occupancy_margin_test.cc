// Occupancy margin: equal to the brute-force max over all cells of O(c') - d_chamfer(c, c') /
// margin on a random grey field, the truncated distance transform of one occupied cell, the
// identity at margin 0 and a size mismatch named.
#include "occupancy/occupancy_margin.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace g2dp {
namespace {

GridSpec SmallGrid(int nx, int ny, double resolution) {
  GridSpec spec;
  spec.size_x = nx;
  spec.size_y = ny;
  spec.resolution = resolution;
  spec.origin_x = 0.0;
  spec.origin_y = 0.0;
  return spec;
}

// 8-neighbour chamfer distance between cells in metres: axial steps res, diagonal sqrt(2) res.
double Chamfer(int di, int dj, double res) {
  const int a = std::abs(di), b = std::abs(dj);
  return (std::max(a, b) - std::min(a, b) + std::sqrt(2.0) * std::min(a, b)) * res;
}

// Applies the margin to a sparse random grey field on an nx x ny grid and compares every cell
// with the brute-force maximum.
void ExpectBruteForceDilation(int nx, int ny, unsigned seed) {
  const GridSpec spec = SmallGrid(nx, ny, 0.5);
  const int slices = 3;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> occupancy(spec.cells() * slices);
  for (float& v : occupancy) v = u(rng) < 0.1f ? u(rng) : 0.0f;  // sparse grey peaks
  const std::vector<float> original = occupancy;
  const double margin = 1.7;
  ApplyOccupancyMargin(spec, slices, margin, &occupancy);
  for (int t = 0; t < slices; ++t) {
    const float* in = original.data() + t * spec.cells();
    const float* out = occupancy.data() + t * spec.cells();
    for (int j = 0; j < spec.size_y; ++j) {
      for (int i = 0; i < spec.size_x; ++i) {
        double expected = 0.0;
        for (int jj = 0; jj < spec.size_y; ++jj) {
          for (int ii = 0; ii < spec.size_x; ++ii) {
            const double d = Chamfer(ii - i, jj - j, spec.resolution);
            expected = std::max(expected, in[jj * spec.size_x + ii] - d / margin);
          }
        }
        ASSERT_NEAR(out[j * spec.size_x + i], expected, 2e-6)
            << nx << "x" << ny << " slice " << t << " cell " << i << " " << j;
      }
    }
  }
}

TEST(OccupancyMarginTest, EqualsBruteForceDilationOnAGreyField) {
  ExpectBruteForceDilation(23, 17, 5);
  // Grids one or two cells wide or tall, where a row has no interior.
  ExpectBruteForceDilation(1, 9, 6);
  ExpectBruteForceDilation(2, 7, 7);
  ExpectBruteForceDilation(9, 1, 8);
  ExpectBruteForceDilation(9, 2, 9);
}

TEST(OccupancyMarginTest, OneOccupiedCellBecomesATruncatedDistanceTransform) {
  const GridSpec spec = SmallGrid(21, 21, 0.5);
  std::vector<float> occupancy(spec.cells(), 0.0f);
  occupancy[10 * 21 + 10] = 1.0f;
  ApplyOccupancyMargin(spec, 1, 2.0, &occupancy);
  auto at = [&](int i, int j) { return occupancy[j * 21 + i]; };
  EXPECT_FLOAT_EQ(at(10, 10), 1.0f);
  for (int k = 1; k <= 6; ++k) {
    const float axial = std::max(0.0f, 1.0f - 0.25f * k);  // 0.5 m per cell, 2 m margin
    EXPECT_NEAR(at(10 + k, 10), axial, 1e-6) << k;
    EXPECT_NEAR(at(10, 10 - k), axial, 1e-6) << k;
    const float diagonal = std::max(0.0f, 1.0f - 0.25f * std::sqrt(2.0f) * k);
    EXPECT_NEAR(at(10 - k, 10 + k), diagonal, 1e-6) << k;
  }
  EXPECT_EQ(at(0, 0), 0.0f);
}

TEST(OccupancyMarginTest, ZeroMarginIsTheIdentityAndSizesAreChecked) {
  const GridSpec spec = SmallGrid(5, 4, 0.5);
  std::vector<float> occupancy(spec.cells() * 2, 0.0f);
  occupancy[7] = 0.8f;
  const std::vector<float> original = occupancy;
  ApplyOccupancyMargin(spec, 2, 0.0, &occupancy);
  EXPECT_EQ(occupancy, original);
  std::vector<float> wrong(spec.cells() * 2 - 1);
  try {
    ApplyOccupancyMargin(spec, 2, 1.0, &wrong);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("39"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace g2dp
