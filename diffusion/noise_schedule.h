// The variance-preserving SDE with a linear beta schedule (Diffusion Planner's VPSDE_linear and
// DPM-Solver's NoiseScheduleVP('linear')), on diffusion time t in [0, 1]:
//
//   beta(t)      = beta_min + t (beta_max - beta_min)
//   log alpha_t  = -(1/4) t^2 (beta_max - beta_min) - (1/2) t beta_min
//   sigma_t      = sqrt(1 - alpha_t^2)
//   lambda_t     = log(alpha_t / sigma_t)          (half the log-SNR, decreasing in t)
//
// so that x_t = alpha_t x_0 + sigma_t z and alpha_t^2 + sigma_t^2 = 1.
#pragma once

#include <string>
#include <vector>

namespace g2dp {

struct NoiseScheduleOptions {
  double beta_min = 0.1;
  double beta_max = 20.0;

  template <typename V>
  void Visit(V& v) {
    v("beta_min", beta_min, "beta(0) of the linear VP schedule");
    v("beta_max", beta_max, "beta(1) of the linear VP schedule");
  }
  bool IsValid(std::string* error) const;
};

class NoiseSchedule {
 public:
  explicit NoiseSchedule(const NoiseScheduleOptions& options = {});

  double Beta(double t) const;
  double LogAlpha(double t) const;
  double Alpha(double t) const;
  // sqrt(1 - alpha_t^2), computed as sqrt(-expm1(2 log alpha_t)) for accuracy near t = 0.
  double Sigma(double t) const;
  // lambda_t = log alpha_t - (1/2) log(1 - alpha_t^2).
  double Lambda(double t) const;
  // The t with Lambda(t) = lambda: log alpha = -(1/2) log(1 + e^{-2 lambda}), then the positive
  // root of (1/4) d t^2 + (1/2) b0 t + log alpha = 0, t = -4 log alpha / (b0 + sqrt(b0^2 - 4 d
  // log alpha)) with d = beta_max - beta_min, b0 = beta_min.
  double InverseLambda(double lambda) const;
  // The t with Alpha(t) = exp(log_alpha) (same root as InverseLambda).
  double TimeOfLogAlpha(double log_alpha) const;

  // N + 1 times from t_start down to t_end, uniform in lambda (DPM-Solver's skip_type "logSNR").
  std::vector<double> LogSnrTimesteps(int num_steps, double t_start = 1.0,
                                      double t_end = 1e-3) const;

  const NoiseScheduleOptions& options() const { return options_; }

 private:
  NoiseScheduleOptions options_;
};

}  // namespace g2dp
