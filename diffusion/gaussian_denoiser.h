// An analytic denoiser: the exact posterior mean E[x0 | x_t] when every entry of x0 is
// independent Gaussian, x0_i ~ N(mu_i, s_i^2), and x_t = alpha_t x0 + sigma_t z:
//
//   D(x_t, t)_i = mu_i + alpha_t s_i^2 / (alpha_t^2 s_i^2 + sigma_t^2) (x_t,i - alpha_t mu_i).
//
// Its probability-flow ODE has the closed-form solution used by the tests: the standardised
// value (x_t,i - alpha_t mu_i) / sqrt(alpha_t^2 s_i^2 + sigma_t^2) is constant in t. Built from
// torch ops, so it is differentiable for the `backprop` injection form.
#pragma once

#include <vector>

#include "diffusion/denoiser.h"
#include "diffusion/noise_schedule.h"

namespace g2dp {

class GaussianDenoiser : public ConditionedDenoiser {
 public:
  // mean and stddev: P x 4 values each (one pose block), broadcast over the S samples.
  GaussianDenoiser(std::vector<double> mean, std::vector<double> stddev,
                   const NoiseSchedule& schedule);
  std::string_view name() const override { return "gaussian"; }
  torch::Tensor PredictX0(const torch::Tensor& x_t, double t) override;

  // The exact ODE map from x at time t_from to time t_to (t_to = 0 gives the sample).
  double Transport(int index, double x, double t_from, double t_to) const;
  int num_calls() const { return num_calls_; }

 private:
  std::vector<double> mean_, stddev_;
  torch::Tensor mean_tensor_, var_tensor_;
  NoiseSchedule schedule_;
  int num_calls_ = 0;
};

}  // namespace g2dp
