#include "occupancy/unet_tail.h"

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace g2dp {
namespace {

constexpr int kLanes = 8;  // cells per block: one AVX register
constexpr int kBlock = 8;  // output slices accumulated in registers at once
constexpr int kMaxOutputs = 64;
constexpr int kMaxInputs = 64;  // one bit per input plane in a block's mask

// One source coordinate of LibTorch's bilinear resize (align_corners = false): the two source
// indices and their weights for destination index d.
struct Tap {
  int i0, i1;
  float l0, l1;
};

Tap SourceTap(int d, int in_size, int out_size) {
  const float scale = static_cast<float>(in_size) / static_cast<float>(out_size);
  const float s = std::max(scale * (static_cast<float>(d) + 0.5f) - 0.5f, 0.0f);
  const int i0 = std::min(static_cast<int>(std::floor(s)), in_size - 1);
  const float l1 = std::clamp(s - static_cast<float>(i0), 0.0f, 1.0f);
  return {i0, i0 + (i0 < in_size - 1 ? 1 : 0), 1.0f - l1, l1};
}

float Logit(float q, float eps) {
  q = std::clamp(q, eps, 1.0f - eps);
  return std::log(q / (1.0f - q));
}

float Sigmoid(float z) { return 1.0f / (1.0f + std::exp(-z)); }

// exp(x) for 8 floats (Cephes' expf: x = n ln 2 + r, e^r by a degree-5 polynomial; relative error
// about 2e-7 over the clamped range).
__attribute__((target("avx2,fma"))) __m256 Exp8(__m256 x) {
  x = _mm256_min_ps(_mm256_max_ps(x, _mm256_set1_ps(-88.3762626647949f)),
                    _mm256_set1_ps(88.3762626647949f));
  const __m256 n = _mm256_floor_ps(
      _mm256_fmadd_ps(x, _mm256_set1_ps(1.44269504088896341f), _mm256_set1_ps(0.5f)));
  x = _mm256_fnmadd_ps(n, _mm256_set1_ps(0.693359375f), x);
  x = _mm256_fnmadd_ps(n, _mm256_set1_ps(-2.12194440e-4f), x);
  __m256 y = _mm256_set1_ps(1.9875691500e-4f);
  y = _mm256_fmadd_ps(y, x, _mm256_set1_ps(1.3981999507e-3f));
  y = _mm256_fmadd_ps(y, x, _mm256_set1_ps(8.3334519073e-3f));
  y = _mm256_fmadd_ps(y, x, _mm256_set1_ps(4.1665795894e-2f));
  y = _mm256_fmadd_ps(y, x, _mm256_set1_ps(1.6666665459e-1f));
  y = _mm256_fmadd_ps(y, x, _mm256_set1_ps(5.0000001201e-1f));
  y = _mm256_fmadd_ps(y, _mm256_mul_ps(x, x), _mm256_add_ps(x, _mm256_set1_ps(1.0f)));
  const __m256i pow2n =
      _mm256_slli_epi32(_mm256_add_epi32(_mm256_cvtps_epi32(n), _mm256_set1_epi32(127)), 23);
  return _mm256_mul_ps(y, _mm256_castsi256_ps(pow2n));
}

// log(x) for 8 positive normal floats (Cephes' logf: x = m 2^e with m in [sqrt(1/2), sqrt(2)),
// log(m) by a degree-9 polynomial; relative error about 2e-7).
__attribute__((target("avx2,fma"))) __m256 Log8(__m256 x) {
  const __m256 one = _mm256_set1_ps(1.0f);
  const __m256i bits = _mm256_castps_si256(x);
  __m256 e =
      _mm256_cvtepi32_ps(_mm256_sub_epi32(_mm256_srli_epi32(bits, 23), _mm256_set1_epi32(0x7f)));
  e = _mm256_add_ps(e, one);
  x = _mm256_or_ps(_mm256_and_ps(x, _mm256_castsi256_ps(_mm256_set1_epi32(~0x7f800000))),
                   _mm256_set1_ps(0.5f));
  const __m256 small = _mm256_cmp_ps(x, _mm256_set1_ps(0.707106781186547524f), _CMP_LT_OQ);
  e = _mm256_sub_ps(e, _mm256_and_ps(one, small));
  x = _mm256_add_ps(_mm256_sub_ps(x, one), _mm256_and_ps(x, small));
  const __m256 z = _mm256_mul_ps(x, x);
  __m256 y = _mm256_set1_ps(7.0376836292e-2f);
  y = _mm256_fmadd_ps(y, x, _mm256_set1_ps(-1.1514610310e-1f));
  y = _mm256_fmadd_ps(y, x, _mm256_set1_ps(1.1676998740e-1f));
  y = _mm256_fmadd_ps(y, x, _mm256_set1_ps(-1.2420140846e-1f));
  y = _mm256_fmadd_ps(y, x, _mm256_set1_ps(1.4249322787e-1f));
  y = _mm256_fmadd_ps(y, x, _mm256_set1_ps(-1.6668057665e-1f));
  y = _mm256_fmadd_ps(y, x, _mm256_set1_ps(2.0000714765e-1f));
  y = _mm256_fmadd_ps(y, x, _mm256_set1_ps(-2.4999993993e-1f));
  y = _mm256_fmadd_ps(y, x, _mm256_set1_ps(3.3333331174e-1f));
  y = _mm256_mul_ps(_mm256_mul_ps(y, x), z);
  y = _mm256_fmadd_ps(e, _mm256_set1_ps(-2.12194440e-4f), y);
  y = _mm256_fnmadd_ps(z, _mm256_set1_ps(0.5f), y);
  return _mm256_fmadd_ps(e, _mm256_set1_ps(0.693359375f), _mm256_add_ps(x, y));
}

__attribute__((target("avx2,fma"))) bool AllZero(__m256 v) {
  const __m256i bits = _mm256_castps_si256(v);
  return _mm256_testz_si256(bits, bits);
}

// acc[j] += sum over the listed planes c of weights[c, j] x[c, block] for the kBlock outputs j.
__attribute__((target("avx2,fma"))) void SkipBlock(const float* x, long plane_stride,
                                                   const int* planes, int num_planes,
                                                   const float* weights, int weight_stride,
                                                   __m256 acc[kBlock]) {
  for (int k = 0; k < num_planes; ++k) {
    const int c = planes[k];
    const __m256 xv = _mm256_loadu_ps(x + c * plane_stride);
    const float* wc = weights + c * weight_stride;
#pragma GCC unroll 8
    for (int j = 0; j < kBlock; ++j) {
      acc[j] = _mm256_fmadd_ps(_mm256_broadcast_ss(wc + j), xv, acc[j]);
    }
  }
}

}  // namespace

UNetTail::UNetTail(int out_channels, int in_channels, const std::vector<float>& skip_weight,
                   const std::vector<float>& skip_bias, int cv_channel, float cv_eps)
    : out_channels_(out_channels),
      in_channels_(in_channels),
      padded_outputs_((out_channels + kBlock - 1) / kBlock * kBlock),
      has_skip_(!skip_weight.empty()),
      cv_channel_(cv_channel),
      cv_eps_(cv_eps) {
  if (has_skip_ && (skip_weight.size() != static_cast<size_t>(out_channels) * in_channels ||
                    skip_bias.size() != static_cast<size_t>(out_channels))) {
    throw std::invalid_argument("UNetTail: skip weight must be [" + std::to_string(out_channels) +
                                ", " + std::to_string(in_channels) + "] with a bias of " +
                                std::to_string(out_channels) + ", got " +
                                std::to_string(skip_weight.size()) + " and " +
                                std::to_string(skip_bias.size()) + " values");
  }
  if (cv_channel >= 0 && cv_channel + out_channels > in_channels) {
    throw std::invalid_argument("UNetTail: p_cv planes " + std::to_string(cv_channel) + ".." +
                                std::to_string(cv_channel + out_channels - 1) + " exceed the " +
                                std::to_string(in_channels) + " input planes");
  }
  if (in_channels < 1 || in_channels > kMaxInputs) {
    throw std::invalid_argument("UNetTail: 1 to " + std::to_string(kMaxInputs) +
                                " input planes, got " + std::to_string(in_channels));
  }
  if (out_channels < 1 || padded_outputs_ > kMaxOutputs) {
    throw std::invalid_argument("UNetTail: 1 to " + std::to_string(kMaxOutputs) +
                                " output slices, got " + std::to_string(out_channels));
  }
  weight_by_input_.assign(static_cast<size_t>(in_channels) * padded_outputs_, 0.0f);
  bias_.assign(out_channels, 0.0f);
  if (has_skip_) {
    for (int o = 0; o < out_channels; ++o) {
      for (int c = 0; c < in_channels; ++c) {
        weight_by_input_[static_cast<size_t>(c) * padded_outputs_ + o] =
            skip_weight[static_cast<size_t>(o) * in_channels + c];
      }
    }
    bias_ = skip_bias;
  }
}

bool UNetTail::Supported(int in_channels) {
  static const bool supported = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return supported && in_channels >= 1 && in_channels <= kMaxInputs;
}

void UNetTail::Run(const float* head, int head_h, int head_w, const float* x, int h, int w,
                   float* out) {
  const Frame frame{head, head_h, head_w, x, h, w};
  InitScratch(frame, &scratch_);
  RunRegion(frame, {0, out_channels_, 0, h, 0, w}, &scratch_, out);
}

void UNetTail::InitScratch(const Frame& frame, Scratch* scratch) const {
  const int w = frame.w;
  const int column_blocks = (w + kLanes - 1) / kLanes;
  scratch->head_rows.resize(static_cast<size_t>(out_channels_) * frame.head_h * w);
  scratch->head_rows_done.assign(static_cast<size_t>(out_channels_) * frame.head_h * column_blocks,
                                 0);
  scratch->block_planes.assign(static_cast<size_t>(frame.h) * column_blocks, 0);
  scratch->block_planes_done.assign(static_cast<size_t>(frame.h) * column_blocks, 0);
  scratch->row_sums.resize(static_cast<size_t>(padded_outputs_) * w);
  scratch->nonzero.resize(in_channels_);
  scratch->x_index.resize(2 * w);
  scratch->x_weight.resize(2 * w);
  for (int c = 0; c < w; ++c) {
    const Tap t = SourceTap(c, frame.head_w, w);
    scratch->x_index[2 * c] = t.i0;
    scratch->x_index[2 * c + 1] = t.i1;
    scratch->x_weight[2 * c] = t.l0;
    scratch->x_weight[2 * c + 1] = t.l1;
  }
}

// head_rows[o, r, c] = l0 h[o, r, i0] + l1 h[o, r, i1] for the head rows r the region's rows read.
__attribute__((target("avx2,fma"))) void UNetTail::HeadRows(const Frame& frame,
                                                            const Region& region,
                                                            Scratch* scratch) const {
  const int w = frame.w, head_h = frame.head_h;
  const int column_blocks = (w + kLanes - 1) / kLanes;
  const int r_first = SourceTap(region.y_begin, head_h, frame.h).i0;
  const int r_last = SourceTap(region.y_end - 1, head_h, frame.h).i1;
  const int* x_index = scratch->x_index.data();
  const float* x_weight = scratch->x_weight.data();
  for (int o = region.o_begin; o < region.o_end; ++o) {
    for (int r = r_first; r <= r_last; ++r) {
      const long row = static_cast<long>(o) * head_h + r;
      const float* src = frame.head + row * frame.head_w;
      float* dst = scratch->head_rows.data() + row * w;
      uint8_t* done = scratch->head_rows_done.data() + row * column_blocks;
      for (int b = region.x_begin / kLanes; b * kLanes < region.x_end; ++b) {
        if (done[b]) continue;
        done[b] = 1;
        for (int c = b * kLanes; c < std::min((b + 1) * kLanes, w); ++c) {
          dst[c] =
              x_weight[2 * c] * src[x_index[2 * c]] + x_weight[2 * c + 1] * src[x_index[2 * c + 1]];
        }
      }
    }
  }
}

// Which input planes are nonzero in block b of row y.
__attribute__((target("avx2,fma"))) void UNetTail::BlockPlanes(const Frame& frame, int y, int b,
                                                               Scratch* scratch) const {
  const int column_blocks = (frame.w + kLanes - 1) / kLanes;
  const size_t at = static_cast<size_t>(y) * column_blocks + b;
  if (scratch->block_planes_done[at]) return;
  scratch->block_planes_done[at] = 1;
  uint64_t mask = 0;
  if (has_skip_) {
    const long cells = static_cast<long>(frame.h) * frame.w;
    const float* xb = frame.x + static_cast<long>(y) * frame.w + b * kLanes;
    for (int c = 0; c < in_channels_; ++c) {
      if (!AllZero(_mm256_loadu_ps(xb + c * cells))) mask |= uint64_t{1} << c;
    }
  }
  scratch->block_planes[at] = mask;
}

__attribute__((target("avx2,fma"))) void UNetTail::RunRegion(const Frame& frame,
                                                             const Region& region, Scratch* scratch,
                                                             float* out) const {
  const int h = frame.h, w = frame.w, head_h = frame.head_h;
  if (region.o_begin < 0 || region.o_end > out_channels_ || region.o_begin >= region.o_end ||
      region.y_begin < 0 || region.y_end > h || region.y_begin >= region.y_end ||
      region.x_begin < 0 || region.x_end > w || region.x_begin >= region.x_end ||
      region.x_begin % kLanes != 0 || (region.x_end % kLanes != 0 && region.x_end != w)) {
    throw std::invalid_argument(
        "UNetTail::RunRegion: region slices [" + std::to_string(region.o_begin) + ", " +
        std::to_string(region.o_end) + "), rows [" + std::to_string(region.y_begin) + ", " +
        std::to_string(region.y_end) + "), columns [" + std::to_string(region.x_begin) + ", " +
        std::to_string(region.x_end) + ") is not an aligned box of the " +
        std::to_string(out_channels_) + " x " + std::to_string(h) + " x " + std::to_string(w) +
        " output");
  }
  const long cells = static_cast<long>(h) * w;
  const float* x = frame.x;
  HeadRows(frame, region, scratch);
  const float logit_floor = Logit(0.0f, cv_eps_);
  const __m256 floor_v = _mm256_set1_ps(logit_floor);
  const __m256 eps_v = _mm256_set1_ps(cv_eps_);
  const __m256 one_minus_eps_v = _mm256_set1_ps(1.0f - cv_eps_);
  const __m256 one = _mm256_set1_ps(1.0f);
  const int column_blocks = (w + kLanes - 1) / kLanes;
  const int b_first = region.x_begin / kLanes;
  const int b_end = std::min(region.x_end / kLanes, w / kLanes);  // full blocks only
  const int ob_first = region.o_begin / kBlock * kBlock;
  const int ob_end = std::min((region.o_end + kBlock - 1) / kBlock * kBlock, padded_outputs_);
  float* row_sums = scratch->row_sums.data();
  int* nonzero = scratch->nonzero.data();
  for (int y = region.y_begin; y < region.y_end; ++y) {
    const long row = static_cast<long>(y) * w;
    // The skip's sums of each block over its nonzero planes, into the row buffer.
    for (int b = b_first; b < b_end; ++b) {
      BlockPlanes(frame, y, b, scratch);
      int num_nonzero = 0;
      for (uint64_t m = scratch->block_planes[static_cast<size_t>(y) * column_blocks + b]; m != 0;
           m &= m - 1) {
        nonzero[num_nonzero++] = __builtin_ctzll(m);
      }
      for (int ob = ob_first; ob < ob_end; ob += kBlock) {
        __m256 acc[kBlock];
        for (int j = 0; j < kBlock; ++j) acc[j] = _mm256_setzero_ps();
        SkipBlock(x + row + b * kLanes, cells, nonzero, num_nonzero, weight_by_input_.data() + ob,
                  padded_outputs_, acc);
        for (int j = 0; j < kBlock; ++j) {
          _mm256_storeu_ps(row_sums + (ob + j) * w + b * kLanes, acc[j]);
        }
      }
    }
    // Per slice along the row: + bias + up(h) + logit_eps(p_cv), sigmoid, store.
    const Tap ty = SourceTap(y, head_h, h);
    const __m256 l0y = _mm256_set1_ps(ty.l0), l1y = _mm256_set1_ps(ty.l1);
    for (int o = region.o_begin; o < region.o_end; ++o) {
      const float* r0 = scratch->head_rows.data() + (static_cast<long>(o) * head_h + ty.i0) * w;
      const float* r1 = scratch->head_rows.data() + (static_cast<long>(o) * head_h + ty.i1) * w;
      const float* sums = row_sums + o * w;
      const float* q_row = cv_channel_ >= 0 ? x + (cv_channel_ + o) * cells + row : nullptr;
      float* out_row = out + o * cells + row;
      const __m256 bias = _mm256_set1_ps(bias_[o]);
      for (int b = b_first; b < b_end; ++b) {
        const int col = b * kLanes;
        const __m256 up = _mm256_fmadd_ps(l0y, _mm256_loadu_ps(r0 + col),
                                          _mm256_mul_ps(l1y, _mm256_loadu_ps(r1 + col)));
        __m256 v = _mm256_add_ps(_mm256_add_ps(_mm256_loadu_ps(sums + col), bias), up);
        if (q_row) {
          const __m256 q = _mm256_loadu_ps(q_row + col);
          if (_mm256_movemask_ps(_mm256_cmp_ps(q, eps_v, _CMP_GT_OQ)) == 0) {
            v = _mm256_add_ps(v, floor_v);
          } else {
            const __m256 qc = _mm256_min_ps(_mm256_max_ps(q, eps_v), one_minus_eps_v);
            v = _mm256_add_ps(v, Log8(_mm256_div_ps(qc, _mm256_sub_ps(one, qc))));
          }
        }
        const __m256 e = Exp8(_mm256_sub_ps(_mm256_setzero_ps(), v));
        _mm256_storeu_ps(out_row + col, _mm256_div_ps(one, _mm256_add_ps(one, e)));
      }
      // Cells past the last full block of the row.
      for (int col = std::max(b_end * kLanes, region.x_begin); col < region.x_end; ++col) {
        float v = bias_[o] + ty.l0 * r0[col] + ty.l1 * r1[col];
        if (has_skip_) {
          for (int c = 0; c < in_channels_; ++c) {
            v += weight_by_input_[static_cast<size_t>(c) * padded_outputs_ + o] *
                 x[c * cells + row + col];
          }
        }
        if (q_row) v += Logit(q_row[col], cv_eps_);
        out_row[col] = Sigmoid(v);
      }
    }
  }
}

}  // namespace g2dp
