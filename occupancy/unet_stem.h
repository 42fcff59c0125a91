// The occupancy U-Net's stem for inference (unet_model.h: conv3x3, stride 2, padding 1, then
// ReLU), computed over the nonzero input cells only. For output channel o and cell (i, j) of the
// ho x wo = ceil(h / 2) x ceil(w / 2) grid:
//
//   y[o, i, j] = relu( b[o] + sum_{c, a, e} W[o, c, a, e] x[c, 2i + a - 1, 2j + e - 1] )
//
// (x zero outside the grid). Instead of visiting the 9 C taps of every output cell, it visits
// every nonzero input cell x[c, r, s] once and adds x[c, r, s] W[:, c, a, e] to the one to four
// output cells (i, j) with 2i + a - 1 = r and 2j + e - 1 = s; an input cell that is zero adds
// nothing, so skipping it is exact. The BEV planes are mostly empty (agents, lanes, p_cv blobs:
// about 9 % of the cells of the shipped input are nonzero), which is where the time goes. The sum
// runs in another order than LibTorch's, so the result agrees with it up to float rounding.
#pragma once

#include <vector>

namespace g2dp {

class UNetStem {
 public:
  // weight [O, C, 3, 3] and bias [O], row-major as LibTorch stores them.
  UNetStem(int out_channels, int in_channels, const std::vector<float>& weight,
           const std::vector<float>& bias);

  // x [C, h, w] -> out [O, (h + 1) / 2, (w + 1) / 2], contiguous floats.
  void Run(const float* x, int h, int w, float* out);

  // Whether this CPU runs the kernel (AVX2 and FMA) for out_channels outputs (<= 64).
  static bool Supported(int out_channels);

 private:
  // The output rows (or columns) that input row r feeds through tap a of a stride-2, padding-1,
  // 3-tap kernel: 2 i + a - 1 = r. An even r feeds i = r / 2 by a = 1; an odd r feeds (r + 1) / 2
  // by a = 0 (when inside the output) and (r - 1) / 2 by a = 2.
  struct Taps {
    int count = 0;
    int index[2];  // output row / column
    int tap[2];    // a
  };
  static Taps TapsOf(int r, int out_size);
  // Adds v W[:, c, a, e] to the accumulator of output cell `cell` (channels last).
  void Add(float v, const float* w, float* acc) const;

  int out_channels_, in_channels_, padded_;
  std::vector<float> weight_;  // [C, 3, 3, padded_]: W with the output channel last, zero-padded
  std::vector<float> bias_;    // [padded_]
  std::vector<float> acc_;     // [ho, wo, padded_]: the sums of one Run
  std::vector<Taps> columns_;  // TapsOf each input column of the last Run's width
};

}  // namespace g2dp
