// The denoiser seen by the sampler: x0_hat = D(x_t, t), already conditioned on one planning
// call's scene, so the sampler knows nothing about networks or features. Tests plug in an
// analytic denoiser (gaussian_denoiser.h); the planner plugs in the scene network
// (denoiser_net.h) or an external TorchScript model (torchscript_denoiser.h).
//
// Tensors are float32 [S, P, 4] in the normalised ego-centric space of guidance/sampler_hook.h:
// S samples, P poses (pose 0 = current state), (x, y, cos, sin) normalised by NormalisedState.
#pragma once

#include <torch/torch.h>

#include <string_view>

#include "diffusion/features.h"

namespace g2dp {

class ConditionedDenoiser {
 public:
  virtual ~ConditionedDenoiser() = default;
  virtual std::string_view name() const = 0;
  // The x0 prediction at diffusion time t. When x_t requires grad, the result must be
  // differentiable with respect to x_t (the sampler's `backprop` injection takes a
  // vector-Jacobian product through it).
  virtual torch::Tensor PredictX0(const torch::Tensor& x_t, double t) = 0;
};

// A denoiser conditioned on scene features, once per planning call.
class SceneDenoiser : public ConditionedDenoiser {
 public:
  // Encodes the scene (batch 1); every PredictX0 until the next call uses it.
  virtual void Condition(const SceneFeatures& features) = 0;
  // The feature layout the model expects.
  virtual const FeatureOptions& feature_options() const = 0;
};

}  // namespace g2dp
