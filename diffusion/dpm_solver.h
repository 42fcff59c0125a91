// DPM-Solver++ (data prediction), multistep, for the VP SDE of noise_schedule.h, as Diffusion
// Planner samples (reference_planners.md 2.1): N steps uniform in lambda from t_start = 1 to
// t_end = 1e-3, the first step first order, then order 2, and a final denoise-to-zero, i.e.
// N + 1 network evaluations (11 for N = 10).
//
// With h = lambda_{k+1} - lambda_k and m_k = x0_hat at t_k, one update from t_k to t_{k+1} is
//   first order:  x <- (sigma_{k+1} / sigma_k) x - alpha_{k+1} expm1(-h) m_k
//   second order: x <- (sigma_{k+1} / sigma_k) x - alpha_{k+1} expm1(-h) (m_k + D / 2),
//                 D = (m_k - m_{k-1}) h / (lambda_k - lambda_{k-1}).
// The future poses start as initial_noise_scale * N(0, I), or, given a prior x0 (a warm start),
// as alpha_{t_start} x0_prior + initial_noise_scale sigma_{t_start} N(0, I): the forward process
// at t_start from the prior, at the sampler's temperature. After every update (and after the
// denoise-to-zero) a corrector pins pose 0 of every sample to the current state.
//
// Guidance enters through a SamplerHook (guidance/sampler_hook.h), consulted at every network
// evaluation; the sampler applies x0_hat <- x0_hat - lambda_t (sigma_t^2 / alpha_t) g itself, with
// g either the hook's dE/dx0 (x0_straight_through) or its vector-Jacobian product through the
// denoiser (backprop), `inner_steps` times. A null hook means unguided; there is no other branch
// on guidance.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "diffusion/denoiser.h"
#include "diffusion/noise_schedule.h"
#include "guidance/sampler_hook.h"

namespace g2dp {

struct DpmSolverOptions {
  int num_steps = 10;
  int order = 2;
  double t_start = 1.0;
  double t_end = 1e-3;
  bool denoise_to_zero = true;
  double initial_noise_scale = 0.5;
  NoiseScheduleOptions schedule;

  template <typename V>
  void Visit(V& v) {
    v("num_steps", num_steps, "solver steps N (N + 1 network evaluations with denoise_to_zero)");
    v("order", order, "multistep order, 1 or 2 (the first step is always first order)");
    v("t_start", t_start, "diffusion time of the initial noise");
    v("t_end", t_end, "last solver time (DPM-Solver's 1 / total_N)");
    v("denoise_to_zero", denoise_to_zero, "final x0 prediction at t_end");
    v("initial_noise_scale", initial_noise_scale, "std of the initial future noise (0.5 as DP)");
    v("schedule", schedule, "VP noise schedule");
  }
  bool IsValid(std::string* error) const;
};

// One sampling call: S samples of P poses, pose 0 pinned to `current_state` (normalised).
struct SampleRequest {
  int num_samples = 1;
  int num_poses = 31;
  std::array<double, 4> current_state = {-0.5, 0.0, 1.0, 0.0};  // (0, 0, 1, 0) normalised
  std::uint64_t seed = 0;  // from DeriveSeed(seed, scenario id, step)
  // Warm start: S x P x 4 normalised states to noise to t_start (null: start from noise alone).
  const std::vector<double>* prior = nullptr;
};

struct SampleResult {
  std::vector<double> x0;  // S x P x 4 normalised, row-major
  int network_evaluations = 0;
  int guided_evaluations = 0;    // evaluations whose x0_hat the hook corrected
  int guidance_failures = 0;     // hook reported a non-finite energy / gradient
  std::vector<double> energies;  // per sample, from the last guided evaluation (empty if none)
  bool finite = true;            // every entry of x0 finite
  std::string summary;
};

// What happened at each network evaluation (for tests and diagnostics; costs copies).
struct SamplerTrace {
  struct Entry {
    SamplerStep step;
    bool guided = false;
    std::vector<double> x_t, x0_raw, x0_corrected;
  };
  std::vector<Entry> entries;
};

class DpmSolverSampler {
 public:
  explicit DpmSolverSampler(const DpmSolverOptions& options = {});

  // Samples into `result` (buffers reused across calls). `hook` may be null (unguided).
  void Sample(ConditionedDenoiser& denoiser, const SampleRequest& request, SamplerHook* hook,
              SampleResult* result, SamplerTrace* trace = nullptr);
  SampleResult Sample(ConditionedDenoiser& denoiser, const SampleRequest& request,
                      SamplerHook* hook = nullptr, SamplerTrace* trace = nullptr);

  const std::vector<double>& timesteps() const { return times_; }
  const NoiseSchedule& schedule() const { return schedule_; }
  const DpmSolverOptions& options() const { return options_; }
  int network_evaluations() const {
    return options_.num_steps + (options_.denoise_to_zero ? 1 : 0);
  }

 private:
  // x0_hat at (step, t) for x_ (into x0), with the hook's correction applied.
  void Evaluate(ConditionedDenoiser& denoiser, int step, double t, SamplerHook* hook,
                std::vector<double>* x0, SampleResult* result, SamplerTrace* trace);
  // Applies the hook's correction to x0 in place; on a failed gradient x0 is restored.
  void Correct(SamplerHook* hook, const SamplerStep& st, const torch::Tensor& x_t,
               const torch::Tensor& x0_out, std::vector<double>* x0, SampleResult* result);
  void PinCurrentState();
  void InitialNoise(std::uint64_t seed);

  DpmSolverOptions options_;
  NoiseSchedule schedule_;
  std::vector<double> times_, lambdas_;
  // Per-call state, reused.
  SampleRequest request_;
  std::vector<double> x_, m_prev_, m_cur_, grad_, energies_, x0_backup_;
  std::vector<float> x_float_;
};

}  // namespace g2dp
