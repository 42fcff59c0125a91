// A linear layer's inference path for the few rows of a batch-1 denoiser call:
//
//   y[m, n] = b[n] + sum_k x[m, k] W[n, k]        (torch::nn::Linear: y = x W^T + b)
//
// At batch 1 the decoder multiplies 1-16 rows by each weight matrix. OpenBLAS repacks the whole
// weight matrix at every call, which costs as much as the product itself at these sizes, and
// LibTorch's one-row path is slower still. PackedLinear packs the weights once into panels of 16
// output columns (P[panel][k][16], the last panel zero-padded) and runs a register-blocked
// AVX2 / FMA kernel over them: up to 6 rows x 16 columns of accumulators, k innermost, so each
// output element is the same sequence of fused multiply-adds whatever the number of rows (a row's
// result does not depend on the batch around it).
//
// PackedLinear is a torch::nn::Linear (same parameters, names and checkpoints) whose forward
// takes that path. The packed copy is rebuilt when the weights change (their storage or version
// counter: an optimizer step, a checkpoint load). It falls back to the Linear's own forward, bit
// for bit, when autograd is recording (training), the input is not float32 on the CPU, there are
// more than kMaxRows rows (OpenBLAS is faster there), or the CPU lacks AVX2 / FMA. Calls may run
// concurrently, but not while the weights change.
#pragma once

#include <torch/torch.h>

#include <atomic>
#include <cstdint>
#include <mutex>
#include <vector>

namespace g2dp {

class PackedLinearImpl : public torch::nn::LinearImpl {
 public:
  static constexpr int64_t kMaxRows = 32;
  using torch::nn::LinearImpl::LinearImpl;

  // x [..., in] -> [..., out].
  torch::Tensor forward(const torch::Tensor& x);

  // Whether this machine runs the packed kernel (AVX2 and FMA).
  static bool Supported();
  // A process-wide switch (default on) for benchmarks and tests that compare the packed path with
  // LibTorch's: off, every PackedLinear runs the Linear's own forward.
  static void SetEnabled(bool enabled);

 private:
  void PackIfChanged();

  std::mutex mutex_;
  const void* packed_from_ = nullptr;
  int64_t packed_version_ = -1;
  int64_t in_ = 0, out_ = 0;
  std::vector<float> panels_, bias_;  // [ceil(out / 16)][in][16], [ceil(out / 16) * 16]
};
TORCH_MODULE(PackedLinear);

}  // namespace g2dp
