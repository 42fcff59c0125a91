// The occupancy U-Net's full-resolution output stage (unet_model.h: head upsampling, input skip,
// cv_prior and the sigmoid), fused into one pass over the grid for inference. For every output
// slice o and cell p of the H x W grid:
//
//   O[o, p] = sigmoid( up(h)[o, p] + b[o] + sum_c W[o, c] x[c, p] + logit_eps(x[c_cv + o, p]) )
//
// with h [T, Hh, Wh] the head's output at half resolution, up() LibTorch's bilinear resize to
// H x W (align_corners = false: source coordinate s = (d + 0.5) Hh / H - 0.5, clamped at 0),
// (W, b) the 1x1 input skip [T, C] (absent: 0), and logit_eps(q) = log(q' / (1 - q')) with
// q' = clamp(q, eps, 1 - eps) on the p_cv plane c_cv + o (absent without cv_prior).
//
// Equal to LibTorch's sequence of operators up to float rounding (about 1e-6), without its six
// full-resolution temporaries of T H W floats. Blocks of 8 cells whose input plane is all zero are
// skipped in the skip's sum (exact: they add 0), and a p_cv block at or below eps takes the
// constant logit_eps(eps); the BEV planes are mostly empty, so this is where the time goes.
#pragma once

#include <cstdint>
#include <vector>

namespace g2dp {

class UNetTail {
 public:
  // skip_weight [T, C] row-major and skip_bias [T], both empty without an input skip;
  // cv_channel: the input plane of p_cv slice 0, or -1 without cv_prior.
  UNetTail(int out_channels, int in_channels, const std::vector<float>& skip_weight,
           const std::vector<float>& skip_bias, int cv_channel, float cv_eps);

  // head [T, head_h, head_w], x [C, h, w] and out [T, h, w], all contiguous floats.
  void Run(const float* head, int head_h, int head_w, const float* x, int h, int w, float* out);

  // Whether this CPU runs the fused kernel (AVX2 and FMA) for in_channels input planes (<= 64).
  static bool Supported(int in_channels);

 private:
  int out_channels_, in_channels_, padded_outputs_;
  bool has_skip_;
  int cv_channel_;
  float cv_eps_;
  std::vector<float> weight_by_input_;  // [C, padded_outputs_]: W transposed, zero-padded
  std::vector<float> bias_;             // [T]
  std::vector<float> head_rows_;        // [T, head_h, w]: h resized along x only
  std::vector<int> x_index_;            // [w, 2]: the two head columns of each output column
  std::vector<float> x_weight_;         // [w, 2]: their weights
  std::vector<float> row_sums_;         // [padded_outputs_, w]: the skip's sums of one row
  std::vector<uint64_t> block_planes_;  // per block of the row: bit c set if plane c is nonzero
  std::vector<int> nonzero_;            // the set bits of one block's mask
};

}  // namespace g2dp
