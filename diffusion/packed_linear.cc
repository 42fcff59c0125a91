#include "diffusion/packed_linear.h"

#include <immintrin.h>

#include <algorithm>

namespace g2dp {
namespace {

constexpr int kPanel = 16;  // output columns per panel: two 8-float AVX registers
constexpr int kRows = 6;    // rows per register block: 12 accumulators of the 16 registers

// out[r, 0:cols] = bias + sum_k x[r, k] panel[k, 0:16] for rows r < R (row stride ldx / ldo).
template <int R>
__attribute__((target("avx2,fma"))) void PanelBlock(const float* x, int64_t ldx, const float* panel,
                                                    int64_t k_size, const float* bias, float* out,
                                                    int64_t ldo, int cols) {
  __m256 acc[R][2];
  for (int r = 0; r < R; ++r) {
    acc[r][0] = _mm256_loadu_ps(bias);
    acc[r][1] = _mm256_loadu_ps(bias + 8);
  }
  for (int64_t k = 0; k < k_size; ++k) {
    const __m256 w0 = _mm256_loadu_ps(panel + k * kPanel);
    const __m256 w1 = _mm256_loadu_ps(panel + k * kPanel + 8);
#pragma GCC unroll 6
    for (int r = 0; r < R; ++r) {
      const __m256 xb = _mm256_broadcast_ss(x + r * ldx + k);
      acc[r][0] = _mm256_fmadd_ps(xb, w0, acc[r][0]);
      acc[r][1] = _mm256_fmadd_ps(xb, w1, acc[r][1]);
    }
  }
  for (int r = 0; r < R; ++r) {
    if (cols == kPanel) {
      _mm256_storeu_ps(out + r * ldo, acc[r][0]);
      _mm256_storeu_ps(out + r * ldo + 8, acc[r][1]);
    } else {
      alignas(32) float row[kPanel];
      _mm256_store_ps(row, acc[r][0]);
      _mm256_store_ps(row + 8, acc[r][1]);
      std::copy(row, row + cols, out + r * ldo);
    }
  }
}

using BlockFn = void (*)(const float*, int64_t, const float*, int64_t, const float*, float*,
                         int64_t, int);
constexpr BlockFn kBlocks[kRows + 1] = {nullptr,       PanelBlock<1>, PanelBlock<2>, PanelBlock<3>,
                                        PanelBlock<4>, PanelBlock<5>, PanelBlock<6>};

std::atomic<bool> enabled{true};

}  // namespace

void PackedLinearImpl::SetEnabled(bool on) { enabled = on; }

bool PackedLinearImpl::Supported() {
  static const bool supported = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return supported;
}

void PackedLinearImpl::PackIfChanged() {
  const torch::Tensor& w = weight;
  if (packed_from_ == w.data_ptr() && packed_version_ == w._version()) return;
  out_ = w.size(0);
  in_ = w.size(1);
  const int64_t panels = (out_ + kPanel - 1) / kPanel;
  panels_.assign(panels * in_ * kPanel, 0.0f);
  bias_.assign(panels * kPanel, 0.0f);
  const torch::Tensor wc = w.detach().to(torch::kFloat32).contiguous();
  const float* src = wc.data_ptr<float>();
  for (int64_t n = 0; n < out_; ++n) {
    float* dst = panels_.data() + (n / kPanel) * in_ * kPanel + n % kPanel;
    for (int64_t k = 0; k < in_; ++k) dst[k * kPanel] = src[n * in_ + k];
  }
  if (bias.defined()) {
    const torch::Tensor bc = bias.detach().to(torch::kFloat32).contiguous();
    std::copy(bc.data_ptr<float>(), bc.data_ptr<float>() + out_, bias_.begin());
  }
  packed_from_ = w.data_ptr();
  packed_version_ = w._version();
}

torch::Tensor PackedLinearImpl::forward(const torch::Tensor& x) {
  const int64_t in = weight.size(1);
  const int64_t rows = x.dim() == 0 ? 0 : x.numel() / std::max<int64_t>(1, x.size(-1));
  if (torch::GradMode::is_enabled() || !enabled || !Supported() ||
      x.scalar_type() != torch::kFloat32 || !x.device().is_cpu() ||
      weight.scalar_type() != torch::kFloat32 || rows > kMaxRows || x.dim() == 0 ||
      x.size(-1) != in) {
    return torch::nn::LinearImpl::forward(x);
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    PackIfChanged();
  }
  const torch::Tensor xc = x.contiguous();
  std::vector<int64_t> shape = x.sizes().vec();
  shape.back() = out_;
  torch::Tensor y = torch::empty(shape, x.options());
  const float* xp = xc.data_ptr<float>();
  float* yp = y.data_ptr<float>();
  const int64_t panels = (out_ + kPanel - 1) / kPanel;
  for (int64_t p = 0; p < panels; ++p) {
    const float* panel = panels_.data() + p * in_ * kPanel;
    const int cols = static_cast<int>(std::min<int64_t>(kPanel, out_ - p * kPanel));
    for (int64_t m = 0; m < rows; m += kRows) {
      const int block = static_cast<int>(std::min<int64_t>(kRows, rows - m));
      kBlocks[block](xp + m * in_, in_, panel, in_, bias_.data() + p * kPanel,
                     yp + m * out_ + p * kPanel, out_, cols);
    }
  }
  return y;
}

}  // namespace g2dp
