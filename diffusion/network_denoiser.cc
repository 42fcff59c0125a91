#include "diffusion/network_denoiser.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "core/config.h"

namespace g2dp {

NetworkDenoiser::NetworkDenoiser(DenoiserNet net) : net_(std::move(net)) {
  net_->eval();
  t_ = torch::zeros({1}, torch::kFloat32);
}

void NetworkDenoiser::Condition(const SceneFeatures& features) {
  torch::NoGradGuard no_grad;
  scene_ = net_->Encode(features);
}

torch::Tensor NetworkDenoiser::PredictX0(const torch::Tensor& x_t, double t) {
  if (!scene_.tokens.defined()) throw std::logic_error("NetworkDenoiser: Condition() first");
  t_.fill_(t);
  return net_->Decode(x_t, t_, scene_);
}

TorchScriptDenoiser::TorchScriptDenoiser(const std::string& path, const FeatureOptions& features)
    : path_(path), features_(features) {
  try {
    module_ = torch::jit::load(path);
  } catch (const c10::Error& e) {
    throw std::runtime_error(path +
                             ": cannot load TorchScript denoiser: " + e.what_without_backtrace());
  }
  module_.eval();
}

void TorchScriptDenoiser::Condition(const SceneFeatures& features) { scene_ = features; }

torch::Tensor TorchScriptDenoiser::PredictX0(const torch::Tensor& x_t, double t) {
  if (!scene_.ego_current.defined()) throw std::logic_error("TorchScriptDenoiser: Condition()");
  inputs_.clear();
  inputs_.emplace_back(x_t);
  inputs_.emplace_back(torch::full({x_t.size(0)}, t, torch::kFloat32));
  for (const torch::Tensor* x : {&scene_.neighbours, &scene_.statics, &scene_.lanes,
                                 &scene_.lane_speed, &scene_.route_lanes, &scene_.ego_current}) {
    inputs_.emplace_back(*x);
  }
  torch::Tensor out;
  try {
    out = module_.forward(inputs_).toTensor();
  } catch (const c10::Error& e) {
    throw std::runtime_error(path_ +
                             ": TorchScript denoiser failed: " + e.what_without_backtrace());
  }
  if (out.sizes() != x_t.sizes()) {
    throw std::runtime_error(path_ + ": TorchScript denoiser returned shape " +
                             c10::str(out.sizes()) + ", expected " + c10::str(x_t.sizes()));
  }
  return out;
}

void SaveDenoiserCheckpoint(DenoiserNet& net, const std::string& dir) {
  std::filesystem::create_directories(dir);
  torch::save(net, dir + "/model.pt");
  std::ofstream yaml(dir + "/model.yaml");
  yaml << WriteOptions(net->options()) << "\n";
  if (!yaml) throw std::runtime_error(dir + "/model.yaml: cannot write");
}

DenoiserNet LoadDenoiserCheckpoint(const std::string& dir) {
  const std::string yaml = dir + "/model.yaml", weights = dir + "/model.pt";
  if (!std::filesystem::exists(yaml) || !std::filesystem::exists(weights)) {
    throw std::runtime_error(dir + ": not a denoiser checkpoint (needs model.yaml and model.pt)");
  }
  DenoiserNetOptions options;
  ReadOptions(ConfigNode::FromFile(yaml), &options);
  DenoiserNet net(options);
  try {
    torch::load(net, weights);
  } catch (const c10::Error& e) {
    throw std::runtime_error(weights + ": does not match " + yaml + ": " +
                             e.what_without_backtrace());
  }
  return net;
}

}  // namespace g2dp
