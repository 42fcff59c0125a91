// SceneDenoisers for the planner: the built-in network (with checkpoint files) and an external
// TorchScript model following docs/denoiser_contract.md.
#pragma once

#include <torch/script.h>

#include <string>

#include "diffusion/denoiser.h"
#include "diffusion/denoiser_net.h"

namespace g2dp {

// The built-in DenoiserNet: the scene is encoded once per Condition, keys / values cached.
class NetworkDenoiser : public SceneDenoiser {
 public:
  explicit NetworkDenoiser(DenoiserNet net);
  std::string_view name() const override { return "network"; }
  void Condition(const SceneFeatures& features) override;
  torch::Tensor PredictX0(const torch::Tensor& x_t, double t) override;
  const FeatureOptions& feature_options() const override { return net_->options().features(); }
  DenoiserNet& net() { return net_; }

 private:
  DenoiserNet net_;
  EncodedScene scene_;
  torch::Tensor t_;
};

// An external TorchScript module whose forward is
//   forward(x_t [S,P,4], t [S], neighbours, statics, lanes, lane_speed, route_lanes, ego_current)
//     -> x0 [S,P,4]
// with the scene tensors of features.h at batch 1 (see docs/denoiser_contract.md). The scene is
// re-read at every evaluation (the module owns its encoder). Throws std::runtime_error naming the
// file when it cannot be loaded or fails the contract's shape check.
class TorchScriptDenoiser : public SceneDenoiser {
 public:
  TorchScriptDenoiser(const std::string& path, const FeatureOptions& features);
  std::string_view name() const override { return "torchscript"; }
  void Condition(const SceneFeatures& features) override;
  torch::Tensor PredictX0(const torch::Tensor& x_t, double t) override;
  const FeatureOptions& feature_options() const override { return features_; }

 private:
  std::string path_;
  FeatureOptions features_;
  torch::jit::script::Module module_;
  SceneFeatures scene_;
  std::vector<torch::jit::IValue> inputs_;
};

// A trained checkpoint: `<dir>/model.pt` (parameters) and `<dir>/model.yaml` (the
// DenoiserNetOptions that built it). Save creates the directory; Load throws std::runtime_error
// naming the file on missing or mismatching files.
void SaveDenoiserCheckpoint(DenoiserNet& net, const std::string& dir);
DenoiserNet LoadDenoiserCheckpoint(const std::string& dir);

}  // namespace g2dp
