// The interface through which guidance corrects the diffusion sampler (paper section III.C).
// The sampler (diffusion/) has no branches on guidance mode: it asks its hook, at every solver
// step, whether it is active and for the energy gradient at the current x0 prediction, then
// applies the correction itself:
//
//   x0_hat <- x0_hat - lambda_t * (sigma_t^2 / alpha_t) * g,
//
// (per sample scaled down to a largest position shift of max_shift_m() metres when it is set;
// with step_m() set, per sample rescaled to a largest position shift of exactly step_m() metres,
// i.e. the normalised gradient g / max_p |g_p| times step_m(), lambda_t and sigma_t unused),
// where g = dE/dx0 at x0_hat (injection `x0_straight_through`, Diffusion Planner's default: the
// Jacobian of x0_hat w.r.t. x_t is taken as the identity) or g = (d x0_hat / d x_t)^T dE/dx0
// (injection `backprop`, a vector-Jacobian product through the denoiser that only the sampler can
// compute). With `inner_steps` > 1 the correction is applied repeatedly, re-evaluating g.
//
// All buffers are in the model's normalised ego-centric space: S samples x P poses x 4
// (x, y, cos, sin), row-major doubles, pose 0 being the current state, normalised as
// (value - mean) / std with mean (10, 0, 0, 0) and std (20, 20, 1, 1) (see NormalisedState).
// Torch-free on purpose: guidance and refiners build without LibTorch.
#pragma once

#include <memory>
#include <string>
#include <string_view>

namespace g2dp {

enum class InjectionForm { kX0StraightThrough, kBackprop };
InjectionForm StringToInjectionForm(const std::string& name);  // throws naming the value

// Diffusion Planner's state normalisation of (x, y, cos, sin).
struct NormalisedState {
  static constexpr double kMean[4] = {10.0, 0.0, 0.0, 0.0};
  static constexpr double kStd[4] = {20.0, 20.0, 1.0, 1.0};
};

// Where the sampler is: solver step `step` of `num_steps` (0-based; the final denoise-to-zero
// evaluation is step == num_steps), at diffusion time t with alpha_t and sigma_t.
struct SamplerStep {
  int step = 0;
  int num_steps = 10;
  double t = 1.0;
  double alpha = 0.0;
  double sigma = 1.0;
  int num_samples = 1;
  int num_poses = 31;
};

class SamplerHook {
 public:
  virtual ~SamplerHook() = default;
  virtual std::string_view name() const = 0;
  // True when this step is corrected (inside the guidance window and scale > 0).
  virtual bool ActiveAt(const SamplerStep& step) const = 0;
  // lambda_t at this step.
  virtual double Scale(const SamplerStep& step) const = 0;
  virtual InjectionForm injection() const = 0;
  virtual int inner_steps() const = 0;
  // Trust region of one correction, in metres: when a sample's correction would move one of its
  // poses by more than this, the sampler scales that sample's whole correction down so that the
  // largest position shift is exactly this. 0 (the default): no cap.
  virtual double max_shift_m() const { return 0.0; }
  // Normalised step: > 0 rescales every sample's correction to a largest position shift of
  // exactly this many metres (a zero gradient stays zero); 0 keeps the lambda sigma^2 / alpha step.
  virtual double step_m() const { return 0.0; }
  // dE/dx0 at `x0_hat` (S x P x 4, normalised) into `grad` (same shape; pose 0 rows zero), and
  // the energy of each sample into `energies` (S values) when not null. Returns false when the
  // energy or its gradient is not finite; the sampler then leaves x0_hat unchanged and reports it.
  virtual bool EnergyGradient(const SamplerStep& step, const double* x0_hat, double* grad,
                              double* energies) = 0;
};

}  // namespace g2dp
