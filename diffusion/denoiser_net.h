// The scene-conditioned denoiser network (DESIGN.md section 3, paper III.A), ego-only:
//
//   SceneEncoder: per-entity MLPs over neighbours (F x 11 flattened), static objects and lanes
//     (20 x 12 + speed limit), plus one always-valid ego token, fused by `encoder_layers`
//     pre-LN self-attention blocks with a key-padding mask -> context tokens C [B, n, d], n <= 108
//     (the slots after the last valid one of every scene in the batch are dropped: exact);
//     route lanes -> masked max-pooled MLP -> route vector r [B, d].
//   DiT decoder: the 30 future poses of x_t in tokens of `poses_per_token` poses (6 tokens),
//     Linear + position embedding; conditioning c = MLP(sinusoid(t)) + r (+ MLP(ego speed, accel)
//     when ego_dynamics). Each block, with adaLN-Zero modulation (shift, scale, gate) from c:
//       h <- h + g1 * SelfAttn(mod1(LN(h)))
//       h <- h + g2 * CrossAttn(mod2(LN(h)), C)          (masked, keys / values cached per scene)
//       h <- h + g3 * MLP(mod3(LN(h)))
//     Final: modulated LN -> Linear -> x0 of the future poses; pose 0 of x0 is pose 0 of x_t.
//
// Diffusion Planner's decoder has no residual around its cross-attention (a quirk); ours has
// one. The encoder runs once per planning call (Encode), the decoder once per network
// evaluation (Decode). Every linear layer is a PackedLinear (diffusion/packed_linear.h): without
// autograd, calls of at most 32 rows (batch-1 planning) run on weights packed once.
#pragma once

#include <torch/torch.h>

#include <string>
#include <vector>

#include "diffusion/features.h"
#include "diffusion/packed_linear.h"

namespace g2dp {

struct DenoiserNetOptions {
  TORCH_ARG(int, hidden) = 128;
  TORCH_ARG(int, heads) = 4;
  TORCH_ARG(int, encoder_layers) = 1;
  TORCH_ARG(int, decoder_layers) = 2;
  TORCH_ARG(int, mlp_ratio) = 4;
  TORCH_ARG(int, poses_per_token) = 5;
  TORCH_ARG(FeatureOptions, features) = {};

 public:
  template <typename V>
  void Visit(V& v) {
    v("hidden", hidden_, "token width d");
    v("heads", heads_, "attention heads (hidden must divide)");
    v("encoder_layers", encoder_layers_, "self-attention blocks fusing the scene tokens");
    v("decoder_layers", decoder_layers_, "DiT blocks");
    v("mlp_ratio", mlp_ratio_, "MLP width / hidden");
    v("poses_per_token", poses_per_token_, "future poses per trajectory token");
    v("features", features_, "scene feature layout");
  }
  bool IsValid(std::string* error) const;
  int num_tokens() const { return features_.future_poses / poses_per_token_; }
};

// Multi-head attention with separately computable keys / values, so a scene's keys and values
// are computed once and reused by every network evaluation. Broadcasts batch dimensions of 1.
class AttentionImpl : public torch::nn::Module {
 public:
  AttentionImpl(int dim, int heads);
  // [B, N, d] -> keys and values [B, heads, N, d / heads].
  std::pair<torch::Tensor, torch::Tensor> KeyValue(const torch::Tensor& x);
  // softmax(q k^T / sqrt(dh) + bias) v, projected; bias [B, 1, 1, N] additive (0 or -1e9 for
  // padded keys) or undefined.
  torch::Tensor Attend(const torch::Tensor& x, const torch::Tensor& k, const torch::Tensor& v,
                       const torch::Tensor& bias);
  // Self-attention of x.
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& bias);
  // Additive bias from a validity mask [B, N] (true = attend).
  static torch::Tensor MaskBias(const torch::Tensor& mask);

 private:
  torch::Tensor SplitHeads(const torch::Tensor& x) const;
  int heads_;
  PackedLinear q_{nullptr}, kv_{nullptr}, out_{nullptr};
};
TORCH_MODULE(Attention);

// The encoded scene shared by all evaluations of one call: context tokens, their mask, the
// conditioning vector without the time embedding, and per-block cross-attention keys / values.
struct EncodedScene {
  torch::Tensor tokens, mask, bias, condition;
  std::vector<std::pair<torch::Tensor, torch::Tensor>> cross_kv;
};

class DenoiserNetImpl : public torch::nn::Module {
 public:
  explicit DenoiserNetImpl(const DenoiserNetOptions& options = {});

  EncodedScene Encode(const SceneFeatures& features);
  // x0_hat [S, P, 4] for x_t [S, P, 4] at times t [S] (or one value), scene batch 1 or S.
  torch::Tensor Decode(const torch::Tensor& x_t, const torch::Tensor& t, const EncodedScene& scene);
  torch::Tensor forward(const torch::Tensor& x_t, const torch::Tensor& t,
                        const SceneFeatures& features);

  const DenoiserNetOptions& options() const { return options_; }
  int64_t NumParameters() const;

 private:
  struct Block {
    torch::nn::LayerNorm norm1{nullptr}, norm2{nullptr}, norm3{nullptr};
    Attention self_attn{nullptr}, cross_attn{nullptr};
    torch::nn::Sequential mlp{nullptr};
    PackedLinear modulation{nullptr};
  };
  struct EncoderLayer {
    torch::nn::LayerNorm norm1{nullptr}, norm2{nullptr};
    Attention attn{nullptr};
    torch::nn::Sequential mlp{nullptr};
  };
  torch::nn::Sequential Mlp(const std::string& name, int in, int hidden, int out);
  torch::Tensor TimeEmbedding(const torch::Tensor& t);

  DenoiserNetOptions options_;
  torch::nn::Sequential neighbour_mlp_{nullptr}, static_mlp_{nullptr}, lane_mlp_{nullptr},
      route_mlp_{nullptr}, ego_mlp_{nullptr}, time_mlp_{nullptr}, dynamics_mlp_{nullptr},
      mlp_in_{nullptr};
  torch::Tensor type_embedding_, position_embedding_;
  std::vector<EncoderLayer> encoder_;
  torch::nn::LayerNorm encoder_norm_{nullptr};
  std::vector<Block> blocks_;
  torch::nn::LayerNorm final_norm_{nullptr};
  PackedLinear final_modulation_{nullptr}, final_out_{nullptr};
};
TORCH_MODULE(DenoiserNet);

}  // namespace g2dp
