// The learned occupancy predictor's network (LibTorch; this header and unet_model.cc are the only
// occupancy files that include torch).
//
// Input: [B, C_in, H, W] with C_in = C_dyn * T_hist + C_stat planes (BevRasters' dynamic history
// then static map, in their storage order). Output: logits [B, T_occ, H, W]; O = sigmoid(logits).
//
// Architecture, sized for 2 CPU cores (c = base_channels, L = levels):
//   stem   conv3x3 stride 2 (C_in -> c), ReLU                         at H/2
//   enc_l  maxpool2, conv3x3 (c 2^(l-1) -> c 2^l), ReLU, l = 1..L      at H/2^(l+1)
//   dec_l  bilinear x2 to the skip's size, concat skip, conv3x3 (-> c 2^(l-1)), ReLU, l = L..1
//   head   conv3x3 (c -> c), ReLU, conv1x1 (c -> T_occ) at H/2, bilinear to H x W
//   skip   conv1x1 (C_in -> T_occ) at full resolution, added to the logits (keeps footprints
//          sharp; optional)
// The head's bias starts at log(prior / (1 - prior)) so that training starts from O = prior.
//
// cv_prior (a learned residual on the kinematic prior): the last T_occ input planes are the
// constant_velocity predictor's slices p_cv (occupancy/constant_velocity_predictor.h, same grid)
// and the logits are
//   z = head(features) + skip(x) + logit(clamp(p_cv, kCvPriorEps, 1 - kCvPriorEps)),
// with head_out and skip initialised to zero, so the untrained network outputs
// O = clamp(p_cv, kCvPriorEps, 1 - kCvPriorEps) and training learns only the correction.
#pragma once

#include <torch/torch.h>

#include <memory>
#include <string>
#include <vector>

#include "occupancy/bev_rasterizer.h"
#include "occupancy/unet_options.h"
#include "occupancy/unet_stem.h"
#include "occupancy/unet_tail.h"

namespace g2dp {

inline constexpr double kCvPriorEps = 1e-3;

class UNetImpl : public torch::nn::Module {
 public:
  // in_channels counts every input plane (with cv_prior, the last out_channels are p_cv).
  UNetImpl(int in_channels, int out_channels, const UNetOptions& options);
  // [B, C_in, H, W] -> logits [B, T_occ, H, W].
  torch::Tensor forward(const torch::Tensor& x);
  // Inference of one frame: x [1, C_in, H, W] -> out = sigmoid(forward(x)), T_occ H W floats.
  // The full-resolution stage runs fused (occupancy/unet_tail.h) and the stem over the nonzero
  // input cells only (occupancy/unet_stem.h) where the CPU supports them and SetFusedTail(true),
  // SetSparseStem(true) (the defaults); otherwise LibTorch's operators. Equal within 1e-5.
  void Probabilities(const torch::Tensor& x, float* out);
  // Probabilities in two parts, for values computed region by region: the head's logits of one
  // frame x [1, C_in, H, W] at half resolution into *head, and the fused stage that finishes them
  // (UNetTail::RunRegion, with x and *head). Null where the fused stage is disabled or unsupported.
  std::shared_ptr<const UNetTail> HeadForRegions(const torch::Tensor& x, torch::Tensor* head);
  // Process-wide switches of the fused stage and the sparse stem, for benchmarks and tests.
  static void SetFusedTail(bool enabled);
  static void SetSparseStem(bool enabled);

 private:
  // The head's logits at the stem's resolution: [B, T_occ, H / 2, W / 2] (rounded up).
  torch::Tensor HalfResolutionLogits(const torch::Tensor& x);
  // The same from the stem's output h = relu(stem(x)).
  torch::Tensor HeadLogits(torch::Tensor h);
  // The logits [B, T_occ, H, W] from the head's and the input x: up(head) + skip(x) + logit(p_cv).
  torch::Tensor FullResolutionLogits(const torch::Tensor& head, const torch::Tensor& x);
  // relu(stem(x)) of one frame, by the sparse stem where it is enabled and supported.
  torch::Tensor StemOfFrame(const torch::Tensor& x);
  // The fused stage for the current skip weights (rebuilt when they change, e.g. after a load:
  // keyed by the weight's storage and the weight's and bias's version counters).
  std::shared_ptr<UNetTail> Tail();
  // The sparse stem for the current stem weights (rebuilt when they change, as Tail()).
  UNetStem& Stem();
  // A convolution's parameters as they are now: the weight's storage and the weight's and bias's
  // version counters (bumped by every in-place change: an optimizer step, a load). A kernel built
  // from them is stale when the stamp differs.
  struct ParameterStamp {
    const void* data = nullptr;
    int64_t version = -1;
    bool operator==(const ParameterStamp& o) const {
      return data == o.data && version == o.version;
    }
  };
  static ParameterStamp StampOf(const torch::nn::Conv2d& conv);

  torch::nn::Conv2d stem_{nullptr}, head_conv_{nullptr}, head_out_{nullptr}, skip_{nullptr};
  std::vector<torch::nn::Conv2d> encoders_, decoders_;
  int out_channels_ = 0;
  bool cv_prior_ = false;
  std::shared_ptr<UNetTail> tail_;  // shared with deferred predictions made with it
  ParameterStamp tail_stamp_;
  std::unique_ptr<UNetStem> sparse_stem_;
  ParameterStamp stem_stamp_;
};
TORCH_MODULE(UNet);

inline int UNetInputChannels(const BevRasterOptions& raster) {
  return raster.DynamicPlanes() + kNumStaticChannels;
}
// Input planes of a network with these options: the rasters, then num_slices p_cv planes when
// options.cv_prior.
inline int UNetInputChannels(const BevRasterOptions& raster, const UNetOptions& options,
                             int num_slices) {
  return UNetInputChannels(raster) + (options.cv_prior ? num_slices : 0);
}

// Copies the rasters into `out` (UNetInputChannels * cells floats: dynamic planes, then static).
void RastersToInput(const BevRasters& rasters, float* out);

}  // namespace g2dp
