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
//
// RunRegion computes the same values for a box of slices and cells only (a deferred cost volume's
// block, occupancy/cost_volume.h), each value by the same operations as Run: the values of a cell
// do not depend on the region that computed them. Its Scratch remembers what a frame's earlier
// regions computed that a later one shares (head rows resized along x, the blocks' plane masks).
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

  // One frame's inputs: head [T, head_h, head_w] and x [C, h, w], contiguous floats.
  struct Frame {
    const float* head;
    int head_h, head_w;
    const float* x;
    int h, w;
  };
  // Per-frame state of RunRegion: create one per frame (Run makes its own).
  struct Scratch {
    std::vector<float> head_rows;         // [T, head_h, w]: h resized along x only
    std::vector<uint8_t> head_rows_done;  // [T, head_h, column blocks]
    std::vector<uint64_t> block_planes;   // [h, column blocks]: bit c set if plane c is nonzero
    std::vector<uint8_t> block_planes_done;
    std::vector<float> row_sums;  // [padded outputs, w]: the skip's sums of one row
    std::vector<int> nonzero;     // the set bits of one block's mask
    std::vector<int> x_index;     // [w, 2]: the two head columns of each output column
    std::vector<float> x_weight;  // [w, 2]: their weights
  };
  // A box of the output: slices [o_begin, o_end), rows [y_begin, y_end), columns
  // [x_begin, x_end); x_begin a multiple of 8, x_end a multiple of 8 or w.
  struct Region {
    int o_begin, o_end, y_begin, y_end, x_begin, x_end;
  };

  // out [T, h, w] for the whole frame.
  void Run(const float* head, int head_h, int head_w, const float* x, int h, int w, float* out);
  // Readies `scratch` for the regions of `frame` (nothing computed yet).
  void InitScratch(const Frame& frame, Scratch* scratch) const;
  // The region's values of out [T, h, w], nothing else written; `scratch` readied for the frame.
  // Throws std::invalid_argument on a region outside the frame or misaligned columns.
  void RunRegion(const Frame& frame, const Region& region, Scratch* scratch, float* out) const;

  // Whether this CPU runs the fused kernel (AVX2 and FMA) for in_channels input planes (<= 64).
  static bool Supported(int in_channels);

 private:
  int out_channels_, in_channels_, padded_outputs_;
  bool has_skip_;
  int cv_channel_;
  float cv_eps_;
  void HeadRows(const Frame& frame, const Region& region, Scratch* scratch) const;
  void BlockPlanes(const Frame& frame, int y, int b, Scratch* scratch) const;
  std::vector<float> weight_by_input_;  // [C, padded_outputs_]: W transposed, zero-padded
  std::vector<float> bias_;             // [T]
  Scratch scratch_;                     // Run's
};

}  // namespace g2dp
