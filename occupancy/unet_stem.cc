#include "occupancy/unet_stem.h"

#include <immintrin.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace g2dp {
namespace {

constexpr int kLanes = 8;  // output channels per AVX register
constexpr int kMaxOutputs = 64;

}  // namespace

UNetStem::Taps UNetStem::TapsOf(int r, int out_size) {
  Taps t;
  if (r % 2 == 0) {
    t.index[0] = r / 2;
    t.tap[0] = 1;
    t.count = 1;
    return t;
  }
  if ((r + 1) / 2 < out_size) {
    t.index[t.count] = (r + 1) / 2;
    t.tap[t.count++] = 0;
  }
  t.index[t.count] = (r - 1) / 2;
  t.tap[t.count++] = 2;
  return t;
}

UNetStem::UNetStem(int out_channels, int in_channels, const std::vector<float>& weight,
                   const std::vector<float>& bias)
    : out_channels_(out_channels),
      in_channels_(in_channels),
      padded_((out_channels + kLanes - 1) / kLanes * kLanes) {
  if (out_channels < 1 || out_channels > kMaxOutputs || in_channels < 1) {
    throw std::invalid_argument("UNetStem: needs 1..64 outputs and >= 1 input, got " +
                                std::to_string(out_channels) + " and " +
                                std::to_string(in_channels));
  }
  const size_t taps = static_cast<size_t>(in_channels) * 9;
  if (weight.size() != taps * out_channels || bias.size() != static_cast<size_t>(out_channels)) {
    throw std::invalid_argument("UNetStem: weight must be [O, C, 3, 3] and bias [O]");
  }
  weight_.assign(taps * padded_, 0.0f);
  for (int o = 0; o < out_channels; ++o) {
    for (size_t k = 0; k < taps; ++k) weight_[k * padded_ + o] = weight[o * taps + k];
  }
  bias_.assign(padded_, 0.0f);
  std::copy(bias.begin(), bias.end(), bias_.begin());
}

bool UNetStem::Supported(int out_channels) {
  static const bool supported = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return supported && out_channels >= 1 && out_channels <= kMaxOutputs;
}

__attribute__((target("avx2,fma"))) void UNetStem::Add(float v, const float* w, float* acc) const {
  const __m256 value = _mm256_set1_ps(v);
  for (int k = 0; k < padded_; k += kLanes) {
    _mm256_storeu_ps(acc + k,
                     _mm256_fmadd_ps(value, _mm256_loadu_ps(w + k), _mm256_loadu_ps(acc + k)));
  }
}

__attribute__((target("avx2,fma"))) void UNetStem::Run(const float* x, int h, int w, float* out) {
  const int ho = (h + 1) / 2, wo = (w + 1) / 2;
  const size_t out_cells = static_cast<size_t>(ho) * wo;
  acc_.resize(out_cells * padded_);
  for (size_t p = 0; p < out_cells; ++p) {
    std::copy(bias_.begin(), bias_.end(), acc_.begin() + p * padded_);
  }
  if (static_cast<int>(columns_.size()) != w) {
    columns_.resize(w);
    for (int s = 0; s < w; ++s) columns_[s] = TapsOf(s, wo);
  }
  const __m256 zero = _mm256_setzero_ps();
  // Scatters the nonzero cell (r, s) of plane c, value v, to the output cells it feeds.
  auto scatter = [&](int c, const Taps& rows, int s, float v) {
    const Taps& cols = columns_[s];
    for (int u = 0; u < rows.count; ++u) {
      for (int q = 0; q < cols.count; ++q) {
        const float* wt = weight_.data() + ((c * 3 + rows.tap[u]) * 3 + cols.tap[q]) * padded_;
        Add(v, wt,
            acc_.data() + (static_cast<size_t>(rows.index[u]) * wo + cols.index[q]) * padded_);
      }
    }
  };
  for (int c = 0; c < in_channels_; ++c) {
    for (int r = 0; r < h; ++r) {
      const Taps rows = TapsOf(r, ho);
      const float* row = x + (static_cast<size_t>(c) * h + r) * w;
      int s = 0;
      for (; s + kLanes <= w; s += kLanes) {
        // NEQ_UQ: a NaN counts as nonzero and reaches the output, as it does in LibTorch's conv.
        unsigned mask = static_cast<unsigned>(
            _mm256_movemask_ps(_mm256_cmp_ps(_mm256_loadu_ps(row + s), zero, _CMP_NEQ_UQ)));
        while (mask != 0) {
          const int b = __builtin_ctz(mask);
          mask &= mask - 1;
          scatter(c, rows, s + b, row[s + b]);
        }
      }
      for (; s < w; ++s) {
        if (row[s] != 0.0f || row[s] != row[s]) scatter(c, rows, s, row[s]);
      }
    }
  }
  for (int o = 0; o < out_channels_; ++o) {
    float* plane = out + o * out_cells;
    for (size_t p = 0; p < out_cells; ++p) plane[p] = std::max(acc_[p * padded_ + o], 0.0f);
  }
}

}  // namespace g2dp
