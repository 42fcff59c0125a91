#include "diffusion/denoiser_net.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace g2dp {

namespace F = torch::nn::functional;

namespace {

// The slots [0, n) that hold every valid row of the batch: n = 1 + the last slot valid in any
// scene (0 when none is). The slots after it are padding in every scene, so dropping them changes
// no output (as keys they are masked to exactly zero weight, as tokens they are zeroed) and saves
// their share of the encoder's and of the cross-attention's work.
int64_t UsedSlots(const torch::Tensor& valid) {
  const torch::Tensor used = valid.any(0).nonzero();
  return used.numel() == 0 ? 0 : used.max().item<int64_t>() + 1;
}

}  // namespace

bool DenoiserNetOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (hidden_ < 8 || heads_ < 1 || hidden_ % heads_ != 0) {
    return fail("hidden must be >= 8 and divisible by heads");
  }
  if (encoder_layers_ < 0 || decoder_layers_ < 1 || mlp_ratio_ < 1) {
    return fail("need encoder_layers >= 0, decoder_layers >= 1, mlp_ratio >= 1");
  }
  if (poses_per_token_ < 1 || features_.future_poses % poses_per_token_ != 0) {
    return fail("poses_per_token must divide features.future_poses (" +
                std::to_string(features_.future_poses) + ")");
  }
  return features_.IsValid(error);
}

AttentionImpl::AttentionImpl(int dim, int heads) : heads_(heads) {
  q_ = register_module("q", PackedLinear(dim, dim));
  kv_ = register_module("kv", PackedLinear(dim, 2 * dim));
  out_ = register_module("out", PackedLinear(dim, dim));
}

torch::Tensor AttentionImpl::SplitHeads(const torch::Tensor& x) const {
  const int64_t b = x.size(0), n = x.size(1), d = x.size(2);
  return x.view({b, n, heads_, d / heads_}).transpose(1, 2);
}

std::pair<torch::Tensor, torch::Tensor> AttentionImpl::KeyValue(const torch::Tensor& x) {
  std::vector<torch::Tensor> kv = kv_->forward(x).chunk(2, -1);
  return {SplitHeads(kv[0].contiguous()), SplitHeads(kv[1].contiguous())};
}

torch::Tensor AttentionImpl::MaskBias(const torch::Tensor& mask) {
  return (1.0 - mask.to(torch::kFloat32)).mul(-1e9).unsqueeze(1).unsqueeze(1);
}

torch::Tensor AttentionImpl::Attend(const torch::Tensor& x, const torch::Tensor& k,
                                    const torch::Tensor& v, const torch::Tensor& bias) {
  const int64_t b = x.size(0), n = x.size(1), d = x.size(2);
  const torch::Tensor q = SplitHeads(q_->forward(x));
  torch::Tensor scores = torch::matmul(q, k.transpose(-2, -1)) / std::sqrt(double(d / heads_));
  if (bias.defined()) scores = scores + bias;
  const torch::Tensor attended = torch::matmul(torch::softmax(scores, -1), v);
  return out_->forward(attended.transpose(1, 2).reshape({b, n, d}));
}

torch::Tensor AttentionImpl::forward(const torch::Tensor& x, const torch::Tensor& bias) {
  const auto [k, v] = KeyValue(x);
  return Attend(x, k, v, bias);
}

torch::nn::Sequential DenoiserNetImpl::Mlp(const std::string& name, int in, int hidden, int out) {
  return register_module(name, torch::nn::Sequential(PackedLinear(in, hidden), torch::nn::GELU(),
                                                     PackedLinear(hidden, out)));
}

DenoiserNetImpl::DenoiserNetImpl(const DenoiserNetOptions& options) : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("DenoiserNetOptions: " + error);
  const FeatureOptions& f = options_.features();
  const int d = options_.hidden(), mlp = d * options_.mlp_ratio();
  const int lane_in = f.lane_points * kLaneChannels + 2;
  neighbour_mlp_ = Mlp("neighbour_mlp", f.frames() * kNeighbourChannels, d, d);
  static_mlp_ = Mlp("static_mlp", kStaticChannels, d, d);
  lane_mlp_ = Mlp("lane_mlp", lane_in, d, d);
  route_mlp_ = Mlp("route_mlp", f.lane_points * 4, d, d);
  ego_mlp_ = Mlp("ego_mlp", 4, d, d);
  time_mlp_ = Mlp("time_mlp", d, d, d);
  if (f.ego_dynamics) dynamics_mlp_ = Mlp("dynamics_mlp", 2, d, d);
  mlp_in_ = Mlp("mlp_in", options_.poses_per_token() * 4, d, d);
  type_embedding_ = register_parameter("type_embedding", torch::randn({4, d}) * 0.02);
  position_embedding_ =
      register_parameter("position_embedding", torch::randn({options_.num_tokens(), d}) * 0.02);
  auto norm = [d](bool affine) {
    return torch::nn::LayerNorm(torch::nn::LayerNormOptions({d}).elementwise_affine(affine));
  };
  for (int i = 0; i < options_.encoder_layers(); ++i) {
    const std::string p = "encoder" + std::to_string(i) + "_";
    EncoderLayer layer;
    layer.norm1 = register_module(p + "norm1", norm(true));
    layer.norm2 = register_module(p + "norm2", norm(true));
    layer.attn = register_module(p + "attn", Attention(d, options_.heads()));
    layer.mlp = Mlp(p + "mlp", d, mlp, d);
    encoder_.push_back(layer);
  }
  encoder_norm_ = register_module("encoder_norm", norm(true));
  for (int i = 0; i < options_.decoder_layers(); ++i) {
    const std::string p = "block" + std::to_string(i) + "_";
    Block block;
    block.norm1 = register_module(p + "norm1", norm(false));
    block.norm2 = register_module(p + "norm2", norm(false));
    block.norm3 = register_module(p + "norm3", norm(false));
    block.self_attn = register_module(p + "self_attn", Attention(d, options_.heads()));
    block.cross_attn = register_module(p + "cross_attn", Attention(d, options_.heads()));
    block.mlp = Mlp(p + "mlp", d, mlp, d);
    block.modulation = register_module(p + "modulation", PackedLinear(d, 9 * d));
    torch::nn::init::zeros_(block.modulation->weight);  // adaLN-Zero
    torch::nn::init::zeros_(block.modulation->bias);
    blocks_.push_back(block);
  }
  final_norm_ = register_module("final_norm", norm(false));
  final_modulation_ = register_module("final_modulation", PackedLinear(d, 2 * d));
  final_out_ = register_module("final_out", PackedLinear(d, options_.poses_per_token() * 4));
  torch::nn::init::zeros_(final_modulation_->weight);
  torch::nn::init::zeros_(final_modulation_->bias);
  torch::nn::init::zeros_(final_out_->weight);
  torch::nn::init::zeros_(final_out_->bias);
}

int64_t DenoiserNetImpl::NumParameters() const {
  int64_t n = 0;
  for (const torch::Tensor& p : parameters()) n += p.numel();
  return n;
}

torch::Tensor DenoiserNetImpl::TimeEmbedding(const torch::Tensor& t) {
  // Sinusoids of 1000 t at periods from 1 to 10^4 (DiT's TimestepEmbedder).
  const int half = options_.hidden() / 2;
  const torch::Tensor freqs =
      torch::exp(-std::log(10000.0) * torch::arange(half, torch::kFloat32) / half);
  const torch::Tensor args = (t.to(torch::kFloat32) * 1000.0).unsqueeze(-1) * freqs;
  return time_mlp_->forward(torch::cat({torch::cos(args), torch::sin(args)}, -1));
}

EncodedScene DenoiserNetImpl::Encode(const SceneFeatures& features) {
  const int64_t b = features.ego_current.size(0);
  auto valid = [](const torch::Tensor& x) { return x.flatten(2).abs().sum(-1) > 0; };
  const torch::Tensor nb_valid = valid(features.neighbours);
  const torch::Tensor st_valid = features.statics.abs().sum(-1) > 0;
  const torch::Tensor ln_valid = valid(features.lanes);
  const int64_t nb_used = UsedSlots(nb_valid), st_used = UsedSlots(st_valid),
                ln_used = UsedSlots(ln_valid);
  const torch::Tensor nb = features.neighbours.slice(1, 0, nb_used).flatten(2);
  const torch::Tensor lanes = torch::cat(
      {features.lanes.slice(1, 0, ln_used).flatten(2), features.lane_speed.slice(1, 0, ln_used)},
      -1);
  const torch::Tensor ego = features.ego_current.slice(1, 0, 4).unsqueeze(1);
  std::vector<torch::Tensor> groups = {
      ego_mlp_->forward(ego) + type_embedding_[0], neighbour_mlp_->forward(nb) + type_embedding_[1],
      static_mlp_->forward(features.statics.slice(1, 0, st_used)) + type_embedding_[2],
      lane_mlp_->forward(lanes) + type_embedding_[3]};
  EncodedScene scene;
  scene.mask = torch::cat({torch::ones({b, 1}, torch::kBool), nb_valid.slice(1, 0, nb_used),
                           st_valid.slice(1, 0, st_used), ln_valid.slice(1, 0, ln_used)},
                          1);
  scene.bias = AttentionImpl::MaskBias(scene.mask);
  torch::Tensor x = torch::cat(groups, 1);
  for (EncoderLayer& layer : encoder_) {
    x = x + layer.attn->forward(layer.norm1->forward(x), scene.bias);
    x = x + layer.mlp->forward(layer.norm2->forward(x));
  }
  scene.tokens = encoder_norm_->forward(x) * scene.mask.unsqueeze(-1).to(torch::kFloat32);

  const int64_t route_used = std::max<int64_t>(1, UsedSlots(valid(features.route_lanes)));
  const torch::Tensor route_lanes = features.route_lanes.slice(1, 0, route_used);
  const torch::Tensor route_in = route_lanes.slice(3, 0, 4).flatten(2);
  const torch::Tensor route_valid = valid(route_lanes).unsqueeze(-1);
  const torch::Tensor route =
      route_mlp_->forward(route_in).masked_fill(route_valid.logical_not(), -1e4).amax(1);
  scene.condition = route * route_valid.any(1).to(torch::kFloat32);
  if (options_.features().ego_dynamics) {
    scene.condition = scene.condition + dynamics_mlp_->forward(features.ego_current.slice(1, 4, 6));
  }
  for (Block& block : blocks_) scene.cross_kv.push_back(block.cross_attn->KeyValue(scene.tokens));
  return scene;
}

torch::Tensor DenoiserNetImpl::Decode(const torch::Tensor& x_t, const torch::Tensor& t,
                                      const EncodedScene& scene) {
  const int64_t s = x_t.size(0);
  const int tokens = options_.num_tokens(), per = options_.poses_per_token() * 4;
  const torch::Tensor future = x_t.slice(1, 1).reshape({s, tokens, per});
  torch::Tensor h = mlp_in_->forward(future) + position_embedding_;
  const torch::Tensor c = torch::silu(TimeEmbedding(t.reshape({-1})) + scene.condition);
  for (size_t i = 0; i < blocks_.size(); ++i) {
    Block& block = blocks_[i];
    const std::vector<torch::Tensor> m = block.modulation->forward(c).unsqueeze(1).chunk(9, -1);
    auto modulate = [&m](const torch::Tensor& x, int k) { return x * (1 + m[k + 1]) + m[k]; };
    h = h + m[2] * block.self_attn->forward(modulate(block.norm1->forward(h), 0), {});
    const auto& [k, v] = scene.cross_kv[i];
    h = h + m[5] * block.cross_attn->Attend(modulate(block.norm2->forward(h), 3), k, v, scene.bias);
    h = h + m[8] * block.mlp->forward(modulate(block.norm3->forward(h), 6));
  }
  const std::vector<torch::Tensor> fm = final_modulation_->forward(c).unsqueeze(1).chunk(2, -1);
  const torch::Tensor out =
      final_out_->forward(final_norm_->forward(h) * (1 + fm[1]) + fm[0]).reshape({s, -1, 4});
  return torch::cat({x_t.slice(1, 0, 1), out}, 1);
}

torch::Tensor DenoiserNetImpl::forward(const torch::Tensor& x_t, const torch::Tensor& t,
                                       const SceneFeatures& features) {
  return Decode(x_t, t, Encode(features));
}

}  // namespace g2dp
