#include "diffusion/dpm_solver.h"

#include <cassert>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/rng.h"

namespace g2dp {
namespace {

// Standard normal draws by the Box-Muller transform on 53-bit uniforms, so samples are the same
// with every standard library (std::normal_distribution is implementation-defined).
class NormalDraws {
 public:
  explicit NormalDraws(std::uint64_t seed) : rng_(seed) {}
  double Next() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = (static_cast<double>(rng_() >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
    const double u2 = static_cast<double>(rng_() >> 11) * 0x1.0p-53;          // [0, 1)
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * kPi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * kPi * u2);
  }

 private:
  static constexpr double kPi = 3.14159265358979323846;
  Rng rng_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

bool AllFinite(const std::vector<double>& v) {
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

}  // namespace

bool DpmSolverOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (num_steps < 1) return fail("num_steps must be >= 1, got " + std::to_string(num_steps));
  if (order != 1 && order != 2) return fail("order must be 1 or 2, got " + std::to_string(order));
  if (!(t_start <= 1.0 && t_start > t_end && t_end > 0.0)) {
    return fail("need 1 >= t_start > t_end > 0");
  }
  if (!(initial_noise_scale > 0.0)) return fail("initial_noise_scale must be > 0");
  return schedule.IsValid(error);
}

DpmSolverSampler::DpmSolverSampler(const DpmSolverOptions& options)
    : options_(options), schedule_(options.schedule) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("DpmSolverOptions: " + error);
  times_ = schedule_.LogSnrTimesteps(options_.num_steps, options_.t_start, options_.t_end);
  lambdas_.resize(times_.size());
  for (size_t i = 0; i < times_.size(); ++i) lambdas_[i] = schedule_.Lambda(times_[i]);
}

void DpmSolverSampler::InitialNoise(std::uint64_t seed) {
  NormalDraws normal(seed);
  const int s_count = request_.num_samples, p_count = request_.num_poses;
  const std::vector<double>* prior = request_.prior;
  const double alpha = prior != nullptr ? schedule_.Alpha(times_.front()) : 0.0;
  const double sigma = prior != nullptr ? schedule_.Sigma(times_.front()) : 1.0;
  for (int s = 0; s < s_count; ++s) {
    for (int p = 1; p < p_count; ++p) {
      for (int c = 0; c < 4; ++c) {
        const size_t i = (s * p_count + p) * 4 + c;
        const double mean = prior != nullptr ? alpha * (*prior)[i] : 0.0;
        x_[i] = mean + options_.initial_noise_scale * sigma * normal.Next();
      }
    }
  }
  PinCurrentState();
}

void DpmSolverSampler::PinCurrentState() {
  const int p_count = request_.num_poses;
  for (int s = 0; s < request_.num_samples; ++s) {
    for (int c = 0; c < 4; ++c) x_[s * p_count * 4 + c] = request_.current_state[c];
  }
}

namespace {

// max_p |g_p| in metres over poses p >= 1 of one sample's gradient (normalised x, y times std).
double LargestShift(const double* g, int num_poses) {
  double largest = 0.0;
  for (int p = 1; p < num_poses; ++p) {
    largest = std::max(largest, std::hypot(g[p * 4] * NormalisedState::kStd[0],
                                           g[p * 4 + 1] * NormalisedState::kStd[1]));
  }
  return largest;
}

// The multiplier f of one sample's correction x0 -= f g: factor = lambda sigma^2 / alpha, scaled
// down so that the largest position shift f |g_p| is at most `cap` (0: no cap); with `step`
// > 0 instead f = step / max_p |g_p|, the normalised step (0 for a zero gradient).
double StepFactor(const double* g, int num_poses, double factor, double cap, double step) {
  if (step > 0.0) {
    const double largest = LargestShift(g, num_poses);
    return largest > 0.0 ? step / largest : 0.0;
  }
  if (!(cap > 0.0)) return factor;
  const double largest = LargestShift(g, num_poses) * std::abs(factor);
  return largest > cap ? factor * (cap / largest) : factor;
}

}  // namespace

void DpmSolverSampler::Correct(SamplerHook* hook, const SamplerStep& st, const torch::Tensor& x_t,
                               const torch::Tensor& x0_out, std::vector<double>* x0,
                               SampleResult* result) {
  const double factor = hook->Scale(st) * st.sigma * st.sigma / st.alpha;
  const bool backprop = hook->injection() == InjectionForm::kBackprop;
  const int inner = std::max(1, hook->inner_steps());
  const int n = static_cast<int>(x0->size());
  const int pose_stride = 4 * st.num_poses;
  x0_backup_.assign(x0->begin(), x0->end());
  for (int it = 0; it < inner; ++it) {
    if (!hook->EnergyGradient(st, x0->data(), grad_.data(), energies_.data()) ||
        !AllFinite(grad_)) {
      ++result->guidance_failures;
      std::copy(x0_backup_.begin(), x0_backup_.end(), x0->begin());
      return;
    }
    if (backprop) {
      // g <- (d x0_hat / d x_t)^T g by one vector-Jacobian product through the denoiser.
      torch::Tensor cotangent =
          torch::from_blob(grad_.data(), x0_out.sizes(), torch::kFloat64).to(x0_out.scalar_type());
      torch::Tensor vjp = torch::autograd::grad({x0_out}, {x_t}, {cotangent},
                                                /*retain_graph=*/it + 1 < inner,
                                                /*create_graph=*/false, /*allow_unused=*/true)[0];
      if (!vjp.defined()) {
        std::fill(grad_.begin(), grad_.end(), 0.0);
      } else {
        vjp = vjp.to(torch::kFloat64).contiguous();
        std::copy(vjp.data_ptr<double>(), vjp.data_ptr<double>() + n, grad_.begin());
      }
    }
    const double cap = hook->max_shift_m(), step = hook->step_m();
    for (int s = 0; s < st.num_samples; ++s) {
      double* g = grad_.data() + s * pose_stride;
      const double f = StepFactor(g, st.num_poses, factor, cap, step);
      double* x = x0->data() + s * pose_stride;
      for (int i = 4; i < pose_stride; ++i) x[i] -= f * g[i];  // pose 0 is the current state
    }
  }
  result->energies.assign(energies_.begin(), energies_.end());
  ++result->guided_evaluations;
}

void DpmSolverSampler::Evaluate(ConditionedDenoiser& denoiser, int step, double t,
                                SamplerHook* hook, std::vector<double>* x0, SampleResult* result,
                                SamplerTrace* trace) {
  SamplerStep st;
  st.step = step;
  st.num_steps = options_.num_steps;
  st.t = t;
  st.alpha = schedule_.Alpha(t);
  st.sigma = schedule_.Sigma(t);
  st.num_samples = request_.num_samples;
  st.num_poses = request_.num_poses;
  const bool active = hook != nullptr && hook->ActiveAt(st);
  const bool backprop = active && hook->injection() == InjectionForm::kBackprop;

  std::copy(x_.begin(), x_.end(), x_float_.begin());
  const std::vector<int64_t> shape = {request_.num_samples, request_.num_poses, 4};
  torch::Tensor x_t = torch::from_blob(x_float_.data(), shape, torch::kFloat32);
  torch::Tensor out;
  if (backprop) {
    torch::AutoGradMode grad_mode(true);
    x_t = x_t.clone().requires_grad_(true);
    out = denoiser.PredictX0(x_t, t);
  } else {
    torch::NoGradGuard no_grad;
    out = denoiser.PredictX0(x_t, t);
  }
  ++result->network_evaluations;
  const torch::Tensor out_float = out.detach().to(torch::kFloat32).contiguous();
  assert(out_float.numel() == static_cast<int64_t>(x0->size()));
  const float* src = out_float.data_ptr<float>();
  std::copy(src, src + x0->size(), x0->begin());

  SamplerTrace::Entry* entry = nullptr;
  if (trace != nullptr) {
    trace->entries.emplace_back();
    entry = &trace->entries.back();
    entry->step = st;
    entry->guided = active;
    entry->x_t = x_;
    entry->x0_raw = *x0;
  }
  if (active) Correct(hook, st, x_t, out, x0, result);
  if (entry != nullptr) entry->x0_corrected = *x0;
}

void DpmSolverSampler::Sample(ConditionedDenoiser& denoiser, const SampleRequest& request,
                              SamplerHook* hook, SampleResult* result, SamplerTrace* trace) {
  if (request.num_samples < 1 || request.num_poses < 2) {
    throw std::invalid_argument("DpmSolverSampler: need num_samples >= 1 and num_poses >= 2");
  }
  request_ = request;
  const size_t n = static_cast<size_t>(request.num_samples) * request.num_poses * 4;
  if (request.prior != nullptr && request.prior->size() != n) {
    throw std::invalid_argument("DpmSolverSampler: prior has " +
                                std::to_string(request.prior->size()) + " values, need " +
                                std::to_string(n) + " (S x P x 4)");
  }
  x_.assign(n, 0.0);
  m_prev_.assign(n, 0.0);
  m_cur_.assign(n, 0.0);
  grad_.assign(n, 0.0);
  energies_.assign(request.num_samples, 0.0);
  x_float_.resize(n);
  result->network_evaluations = result->guided_evaluations = result->guidance_failures = 0;
  result->energies.clear();
  if (trace != nullptr) trace->entries.clear();

  InitialNoise(request.seed);
  const int steps = options_.num_steps;
  for (int k = 0; k < steps; ++k) {
    Evaluate(denoiser, k, times_[k], hook, &m_cur_, result, trace);
    const double h = lambdas_[k + 1] - lambdas_[k];
    const double ratio = schedule_.Sigma(times_[k + 1]) / schedule_.Sigma(times_[k]);
    const double phi = std::expm1(-h);
    const double alpha_next = schedule_.Alpha(times_[k + 1]);
    const bool second = options_.order == 2 && k > 0;
    const double r_inv = second ? h / (lambdas_[k] - lambdas_[k - 1]) : 0.0;
    for (size_t i = 0; i < n; ++i) {
      const double d = second ? r_inv * (m_cur_[i] - m_prev_[i]) : 0.0;
      x_[i] = ratio * x_[i] - alpha_next * phi * (m_cur_[i] + 0.5 * d);
    }
    PinCurrentState();
    std::swap(m_prev_, m_cur_);
  }
  if (options_.denoise_to_zero) {
    Evaluate(denoiser, steps, times_[steps], hook, &m_cur_, result, trace);
    std::swap(x_, m_cur_);
    PinCurrentState();
  }
  result->x0 = x_;
  result->finite = AllFinite(result->x0);
  std::ostringstream summary;
  summary << result->network_evaluations << " NFE, " << result->guided_evaluations << " guided";
  if (result->guidance_failures > 0) {
    summary << ", " << result->guidance_failures << " guidance failures (x0 left unchanged)";
  }
  if (!result->finite) summary << ", non-finite sample";
  result->summary = summary.str();
}

SampleResult DpmSolverSampler::Sample(ConditionedDenoiser& denoiser, const SampleRequest& request,
                                      SamplerHook* hook, SamplerTrace* trace) {
  SampleResult result;
  Sample(denoiser, request, hook, &result, trace);
  return result;
}

}  // namespace g2dp
