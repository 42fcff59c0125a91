#include "diffusion/dpm_solver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "diffusion/gaussian_denoiser.h"

namespace g2dp {
namespace {

constexpr int kPoses = 31;

// Per-entry Gaussian data: pose 0 fixed at the current state, future entries N(mu, s^2).
struct GaussianData {
  std::vector<double> mean, stddev;
  GaussianData() : mean(kPoses * 4), stddev(kPoses * 4) {
    const std::array<double, 4> current = SampleRequest().current_state;
    for (int p = 0; p < kPoses; ++p) {
      for (int c = 0; c < 4; ++c) {
        const int i = p * 4 + c;
        mean[i] = p == 0 ? current[c] : 0.3 * std::sin(0.2 * p + c) - 0.1 * c;
        stddev[i] = p == 0 ? 0.0 : 0.2 + 0.05 * ((p + c) % 5);
      }
    }
  }
};

// A hook that is active at a fixed set of steps and returns a constant gradient.
class ConstantHook : public SamplerHook {
 public:
  ConstantHook(std::set<int> steps, double scale, InjectionForm form, int inner)
      : steps_(std::move(steps)), scale_(scale), form_(form), inner_(inner) {}
  std::string_view name() const override { return "constant"; }
  bool ActiveAt(const SamplerStep& step) const override { return steps_.count(step.step) > 0; }
  double Scale(const SamplerStep&) const override { return scale_; }
  InjectionForm injection() const override { return form_; }
  int inner_steps() const override { return inner_; }
  double max_shift_m() const override { return cap_m; }
  double step_m() const override { return normalised_step_m; }
  bool EnergyGradient(const SamplerStep& step, const double*, double* grad,
                      double* energies) override {
    ++calls;
    const int n = step.num_samples * step.num_poses * 4;
    for (int i = 0; i < n; ++i) grad[i] = (i % (4 * step.num_poses)) < 4 ? 0.0 : G(i);
    if (energies != nullptr) {
      for (int s = 0; s < step.num_samples; ++s) energies[s] = 1.0 + s;
    }
    return !fail;
  }
  static double G(int i) { return 0.5 - 0.01 * (i % 37); }
  int calls = 0;
  bool fail = false;
  double cap_m = 0.0;
  double normalised_step_m = 0.0;

 private:
  std::set<int> steps_;
  double scale_;
  InjectionForm form_;
  int inner_;
};

SampleRequest Request(int samples, std::uint64_t seed = 7) {
  SampleRequest request;
  request.num_samples = samples;
  request.num_poses = kPoses;
  request.seed = seed;
  return request;
}

TEST(DpmSolverTest, ElevenEvaluationsAtTheReferenceTimes) {
  GaussianData data;
  DpmSolverSampler sampler;
  GaussianDenoiser denoiser(data.mean, data.stddev, sampler.schedule());
  SamplerTrace trace;
  const SampleResult result = sampler.Sample(denoiser, Request(2), nullptr, &trace);
  EXPECT_EQ(result.network_evaluations, 11);
  EXPECT_EQ(denoiser.num_calls(), 11);
  ASSERT_EQ(trace.entries.size(), 11u);
  for (int k = 0; k < 11; ++k) {
    EXPECT_EQ(trace.entries[k].step.step, k);
    EXPECT_DOUBLE_EQ(trace.entries[k].step.t, sampler.timesteps()[k]);
  }
  EXPECT_DOUBLE_EQ(trace.entries[10].step.t, 1e-3);
  EXPECT_TRUE(result.finite);
}

// Largest |sample - exact ODE solution| / s over 16 samples for a given solver configuration.
double WorstOdeError(int num_steps, int order) {
  GaussianData data;
  DpmSolverOptions options;
  options.initial_noise_scale = 1.0;
  options.num_steps = num_steps;
  options.order = order;
  DpmSolverSampler sampler(options);
  GaussianDenoiser denoiser(data.mean, data.stddev, sampler.schedule());
  SamplerTrace trace;
  const SampleResult result = sampler.Sample(denoiser, Request(16), nullptr, &trace);
  const std::vector<double>& x1 = trace.entries[0].x_t;
  double worst = 0.0;
  for (int s = 0; s < 16; ++s) {
    for (int i = 4; i < kPoses * 4; ++i) {
      const int j = s * kPoses * 4 + i;
      const double exact = denoiser.Transport(i, x1[j], 1.0, 0.0);
      worst = std::max(worst, std::abs(result.x0[j] - exact) / data.stddev[i]);
    }
  }
  return worst;
}

TEST(DpmSolverTest, ConvergesToTheExactOdeSolutionForGaussianData) {
  const double second_10 = WorstOdeError(10, 2);
  const double second_40 = WorstOdeError(40, 2);
  const double first_10 = WorstOdeError(10, 1);
  RecordProperty("second_order_10", std::to_string(second_10));
  RecordProperty("second_order_40", std::to_string(second_40));
  RecordProperty("first_order_10", std::to_string(first_10));
  // Measured: 0.087 s at N = 10 (order 2), 0.009 s at N = 40, 0.71 s for order 1 at N = 10.
  EXPECT_LT(second_10, 0.12);
  EXPECT_LT(second_40, 0.02);
  EXPECT_LT(second_40, second_10 / 4.0);  // at least second order in h
  EXPECT_GT(first_10, 2.0 * second_10);
}

TEST(DpmSolverTest, RecoversDataMeanAndVariance) {
  GaussianData data;
  constexpr int kSamples = 2000;
  for (double noise_scale : {1.0, 0.5}) {
    DpmSolverOptions options;
    options.initial_noise_scale = noise_scale;
    DpmSolverSampler sampler(options);
    GaussianDenoiser denoiser(data.mean, data.stddev, sampler.schedule());
    const SampleResult result = sampler.Sample(denoiser, Request(kSamples, 3), nullptr);
    for (int i = 4; i < kPoses * 4; i += 7) {
      double sum = 0.0, sum_sq = 0.0;
      for (int s = 0; s < kSamples; ++s) {
        const double v = result.x0[s * kPoses * 4 + i];
        sum += v;
        sum_sq += v * v;
      }
      const double mean = sum / kSamples;
      const double stddev = std::sqrt(sum_sq / kSamples - mean * mean);
      // The flow is linear for Gaussian data: a prior of std c gives samples of std c * s.
      // Tolerances: 4 standard errors of the mean (s / sqrt(2000) ~ 0.022 s) and 8 % on the std.
      EXPECT_NEAR(mean, data.mean[i], 4.0 * data.stddev[i] / std::sqrt(kSamples)) << i;
      EXPECT_NEAR(stddev, noise_scale * data.stddev[i], 0.08 * noise_scale * data.stddev[i]) << i;
    }
  }
}

TEST(DpmSolverTest, CorrectorHoldsStateZero) {
  GaussianData data;
  data.mean[0] += 0.4;  // a denoiser that disagrees with the current state at pose 0
  data.stddev[1] = 0.3;
  DpmSolverSampler sampler;
  GaussianDenoiser denoiser(data.mean, data.stddev, sampler.schedule());
  SampleRequest request = Request(3);
  request.current_state = {-0.45, 0.02, 0.99, 0.1};
  SamplerTrace trace;
  const SampleResult result = sampler.Sample(denoiser, request, nullptr, &trace);
  for (const SamplerTrace::Entry& entry : trace.entries) {
    for (int s = 0; s < 3; ++s) {
      for (int c = 0; c < 4; ++c) {
        EXPECT_EQ(entry.x_t[s * kPoses * 4 + c], request.current_state[c]);
      }
    }
  }
  for (int s = 0; s < 3; ++s) {
    for (int c = 0; c < 4; ++c) EXPECT_EQ(result.x0[s * kPoses * 4 + c], request.current_state[c]);
  }
}

TEST(DpmSolverTest, SeedDeterminesTheSample) {
  GaussianData data;
  DpmSolverSampler sampler;
  GaussianDenoiser denoiser(data.mean, data.stddev, sampler.schedule());
  const SampleResult a = sampler.Sample(denoiser, Request(2, 11));
  const SampleResult b = sampler.Sample(denoiser, Request(2, 11));
  const SampleResult c = sampler.Sample(denoiser, Request(2, 12));
  EXPECT_EQ(a.x0, b.x0);
  EXPECT_NE(a.x0, c.x0);
}

TEST(DpmSolverTest, NullHookEqualsInactiveHookBitForBit) {
  GaussianData data;
  DpmSolverSampler sampler;
  GaussianDenoiser denoiser(data.mean, data.stddev, sampler.schedule());
  ConstantHook inactive({}, 0.5, InjectionForm::kX0StraightThrough, 1);
  const SampleResult a = sampler.Sample(denoiser, Request(4), nullptr);
  const SampleResult b = sampler.Sample(denoiser, Request(4), &inactive);
  EXPECT_EQ(a.x0, b.x0);
  EXPECT_EQ(inactive.calls, 0);
  EXPECT_EQ(b.guided_evaluations, 0);
}

// x0 moves by exactly -lambda sigma^2 / alpha * g (times inner_steps for a constant g) at the
// active steps, is untouched elsewhere, and pose 0 never moves.
void ExpectConstantShift(InjectionForm form, int inner) {
  GaussianData data;
  DpmSolverSampler sampler;
  GaussianDenoiser denoiser(data.mean, data.stddev, sampler.schedule());
  const double lambda = 0.5;
  ConstantHook hook({7, 8}, lambda, form, inner);
  SamplerTrace trace;
  const SampleResult result = sampler.Sample(denoiser, Request(2), &hook, &trace);
  EXPECT_EQ(result.guided_evaluations, 2);
  EXPECT_EQ(hook.calls, 2 * inner);
  ASSERT_EQ(result.energies.size(), 2u);
  for (const SamplerTrace::Entry& entry : trace.entries) {
    const SamplerStep& st = entry.step;
    const bool active = st.step == 7 || st.step == 8;
    EXPECT_EQ(entry.guided, active);
    const double factor = lambda * st.sigma * st.sigma / st.alpha;
    for (int j = 0; j < 2 * kPoses * 4; ++j) {
      const int i = j % (kPoses * 4);
      double expected = 0.0;
      if (active && i >= 4) {
        // backprop: the Gaussian denoiser's Jacobian is diag(alpha s^2 / (alpha^2 s^2 + sigma^2)).
        const double var = data.stddev[i] * data.stddev[i];
        const double jac = form == InjectionForm::kBackprop
                               ? st.alpha * var / (st.alpha * st.alpha * var + st.sigma * st.sigma)
                               : 1.0;
        expected = -inner * factor * jac * ConstantHook::G(j);
      }
      EXPECT_NEAR(entry.x0_corrected[j] - entry.x0_raw[j], expected,
                  1e-9 + 1e-5 * std::abs(expected))
          << "step " << st.step << " entry " << j;
    }
  }
}

TEST(DpmSolverTest, ConstantGradientShiftsX0StraightThrough) {
  ExpectConstantShift(InjectionForm::kX0StraightThrough, 1);
}
TEST(DpmSolverTest, InnerStepsRepeatTheCorrection) {
  ExpectConstantShift(InjectionForm::kX0StraightThrough, 3);
}
TEST(DpmSolverTest, BackpropAppliesTheDenoiserJacobian) {
  ExpectConstantShift(InjectionForm::kBackprop, 1);
  ExpectConstantShift(InjectionForm::kBackprop, 2);
}

// Largest position shift (metres: normalised x, y times 20) of sample s's correction in `entry`.
double LargestShift(const SamplerTrace::Entry& entry, int s) {
  double largest = 0.0;
  for (int p = 1; p < kPoses; ++p) {
    const int i = (s * kPoses + p) * 4;
    largest =
        std::max(largest, std::hypot(20.0 * (entry.x0_corrected[i] - entry.x0_raw[i]),
                                     20.0 * (entry.x0_corrected[i + 1] - entry.x0_raw[i + 1])));
  }
  return largest;
}

// At the guided steps 7 and 8, each sample's correction in `b` has the direction of its
// correction in `a` and a largest position shift of `shift_m`; returns the smallest and largest
// of a's largest shifts (what the caller needs a's step to be for the test to mean something).
std::pair<double, double> ExpectRescaledCorrections(const SamplerTrace& a, const SamplerTrace& b,
                                                    double shift_m) {
  double smallest = 1e300, biggest = 0.0;
  for (int e : {7, 8}) {
    for (int s = 0; s < 2; ++s) {
      const double largest_a = LargestShift(a.entries[e], s);
      smallest = std::min(smallest, largest_a);
      biggest = std::max(biggest, largest_a);
      EXPECT_NEAR(LargestShift(b.entries[e], s), shift_m, 1e-9);
      for (int i = s * kPoses * 4 + 4; i < (s + 1) * kPoses * 4; ++i) {  // one common factor
        EXPECT_NEAR(b.entries[e].x0_corrected[i] - b.entries[e].x0_raw[i],
                    (a.entries[e].x0_corrected[i] - a.entries[e].x0_raw[i]) * shift_m / largest_a,
                    1e-12);
      }
    }
  }
  return {smallest, biggest};
}

// The Gaussian denoiser sampled with hooks: traces and final samples of two samples each.
struct HookedSampling {
  GaussianData data;
  DpmSolverSampler sampler;
  GaussianDenoiser denoiser{data.mean, data.stddev, sampler.schedule()};
  SamplerTrace Trace(ConstantHook* hook) {
    SamplerTrace trace;
    sampler.Sample(denoiser, Request(2), hook, &trace);
    return trace;
  }
  std::vector<double> X0(ConstantHook* hook) {
    return sampler.Sample(denoiser, Request(2), hook).x0;
  }
};

// With a cap, each sample's correction keeps its direction and its largest position shift is the
// cap when uncapped it would be larger; smaller ones stay.
TEST(DpmSolverTest, MaxShiftCapsTheLargestPositionShiftPerSample) {
  HookedSampling run;
  ConstantHook free({7, 8}, 50.0, InjectionForm::kX0StraightThrough, 1);
  ConstantHook capped = free;
  capped.cap_m = 0.3;
  EXPECT_GT(ExpectRescaledCorrections(run.Trace(&free), run.Trace(&capped), 0.3).first, 0.3)
      << "the test needs corrections above the cap";
  ConstantHook loose = free;
  loose.cap_m = 1e9;  // never binds: bit for bit the uncapped sample
  EXPECT_EQ(run.X0(&loose), run.X0(&free));
}

// The normalised step: each sample's correction keeps the gradient's direction and moves its
// most-shifted pose by exactly step_m metres, whatever lambda is (a small step is enlarged too).
TEST(DpmSolverTest, NormalisedStepMovesTheLargestPoseByExactlyStepM) {
  HookedSampling run;
  ConstantHook free({7, 8}, 0.01, InjectionForm::kX0StraightThrough, 1);
  ConstantHook stepped = free;
  stepped.normalised_step_m = 0.2;
  EXPECT_LT(ExpectRescaledCorrections(run.Trace(&free), run.Trace(&stepped), 0.2).second, 0.2)
      << "the test needs lambda steps below step_m";
  ConstantHook other_lambda({7, 8}, 40.0, InjectionForm::kX0StraightThrough, 1);
  other_lambda.normalised_step_m = 0.2;  // lambda does not enter a normalised step
  EXPECT_EQ(run.X0(&other_lambda), run.X0(&stepped));
}

TEST(DpmSolverTest, FailedGradientLeavesX0UnchangedAndIsReported) {
  GaussianData data;
  DpmSolverSampler sampler;
  GaussianDenoiser denoiser(data.mean, data.stddev, sampler.schedule());
  ConstantHook hook({8}, 0.5, InjectionForm::kX0StraightThrough, 1);
  hook.fail = true;
  SamplerTrace trace;
  const SampleResult result = sampler.Sample(denoiser, Request(1), &hook, &trace);
  EXPECT_EQ(result.guidance_failures, 1);
  EXPECT_EQ(result.guided_evaluations, 0);
  EXPECT_EQ(trace.entries[8].x0_raw, trace.entries[8].x0_corrected);
  EXPECT_NE(result.summary.find("guidance failures"), std::string::npos);
  EXPECT_EQ(result.x0, sampler.Sample(denoiser, Request(1)).x0);
}

TEST(DpmSolverTest, RejectsBadOptions) {
  DpmSolverOptions options;
  options.order = 3;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("order"), std::string::npos);
  EXPECT_THROW(DpmSolverSampler{options}, std::invalid_argument);
}

// A warm start is the forward process at t_start from the prior: x = alpha x_prior + sigma (the
// cold start's noise), pose 0 pinned; from a small t_start the sample stays near the prior.
TEST(DpmSolverTest, WarmStartNoisesThePriorToTStart) {
  GaussianData data;
  DpmSolverOptions options;
  options.t_start = 0.3;
  DpmSolverSampler sampler(options);
  GaussianDenoiser denoiser(data.mean, data.stddev, sampler.schedule());
  std::vector<double> prior(2 * kPoses * 4);
  for (size_t i = 0; i < prior.size(); ++i) prior[i] = data.mean[i % (kPoses * 4)] + 0.1;
  SampleRequest warm = Request(2);
  warm.prior = &prior;
  SamplerTrace cold_trace, warm_trace;
  sampler.Sample(denoiser, Request(2), nullptr, &cold_trace);
  sampler.Sample(denoiser, warm, nullptr, &warm_trace);
  const double alpha = sampler.schedule().Alpha(0.3), sigma = sampler.schedule().Sigma(0.3);
  const std::vector<double>& cold_x = cold_trace.entries[0].x_t;
  const std::vector<double>& warm_x = warm_trace.entries[0].x_t;
  for (size_t i = 0; i < prior.size(); ++i) {
    if (i % (kPoses * 4) < 4) {
      EXPECT_EQ(warm_x[i], cold_x[i]);  // pose 0: the current state
    } else {
      EXPECT_NEAR(warm_x[i], alpha * prior[i] + sigma * cold_x[i], 1e-12);
    }
  }

  // From t_start = 0.02 the sample is the prior plus noise of std 0.5 sigma_t (~0.04), where a
  // cold sample is as far from it as the data's spread.
  options.t_start = 0.02;
  DpmSolverSampler near(options);
  auto farthest_from_prior = [&](const SampleResult& result) {
    double worst = 0.0;
    for (size_t i = 4; i < kPoses * 4; ++i) {
      worst = std::max(worst, std::abs(result.x0[i] - prior[i]));
    }
    return worst;
  };
  const double noise_std = 0.5 * near.schedule().Sigma(0.02);
  EXPECT_LT(farthest_from_prior(near.Sample(denoiser, warm)), 4.0 * noise_std + 0.01);
  EXPECT_GT(farthest_from_prior(sampler.Sample(denoiser, Request(2))), 0.3);
}

TEST(DpmSolverTest, APriorOfTheWrongSizeIsRejected) {
  GaussianData data;
  DpmSolverSampler sampler;
  GaussianDenoiser denoiser(data.mean, data.stddev, sampler.schedule());
  std::vector<double> prior(kPoses * 4);
  SampleRequest request = Request(2);
  request.prior = &prior;
  try {
    sampler.Sample(denoiser, request);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("prior has 124 values, need 248"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace g2dp
