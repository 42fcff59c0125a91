#include "diffusion/noise_schedule.h"

#include <cassert>
#include <cmath>
#include <stdexcept>

namespace g2dp {

bool NoiseScheduleOptions::IsValid(std::string* error) const {
  if (!(beta_min > 0.0) || !(beta_max > beta_min)) {
    if (error)
      *error = "need 0 < beta_min < beta_max, got beta_min " + std::to_string(beta_min) +
               ", beta_max " + std::to_string(beta_max);
    return false;
  }
  return true;
}

NoiseSchedule::NoiseSchedule(const NoiseScheduleOptions& options) : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("NoiseSchedule: " + error);
}

double NoiseSchedule::Beta(double t) const {
  return options_.beta_min + t * (options_.beta_max - options_.beta_min);
}

double NoiseSchedule::LogAlpha(double t) const {
  return -0.25 * t * t * (options_.beta_max - options_.beta_min) - 0.5 * t * options_.beta_min;
}

double NoiseSchedule::Alpha(double t) const { return std::exp(LogAlpha(t)); }

double NoiseSchedule::Sigma(double t) const { return std::sqrt(-std::expm1(2.0 * LogAlpha(t))); }

double NoiseSchedule::Lambda(double t) const {
  const double log_alpha = LogAlpha(t);
  return log_alpha - 0.5 * std::log(-std::expm1(2.0 * log_alpha));
}

double NoiseSchedule::TimeOfLogAlpha(double log_alpha) const {
  const double d = options_.beta_max - options_.beta_min;
  const double b0 = options_.beta_min;
  return -4.0 * log_alpha / (b0 + std::sqrt(b0 * b0 - 4.0 * d * log_alpha));
}

double NoiseSchedule::InverseLambda(double lambda) const {
  // log(1 + e^{-2 lambda}) without overflow for very negative lambda.
  const double x = -2.0 * lambda;
  const double log1p_exp = x > 0.0 ? x + std::log1p(std::exp(-x)) : std::log1p(std::exp(x));
  return TimeOfLogAlpha(-0.5 * log1p_exp);
}

std::vector<double> NoiseSchedule::LogSnrTimesteps(int num_steps, double t_start,
                                                   double t_end) const {
  if (num_steps < 1 || !(t_start > t_end) || !(t_end > 0.0)) {
    throw std::invalid_argument("LogSnrTimesteps: need num_steps >= 1 and t_start > t_end > 0");
  }
  const double lambda_start = Lambda(t_start);
  const double lambda_end = Lambda(t_end);
  std::vector<double> times(num_steps + 1);
  for (int i = 0; i <= num_steps; ++i) {
    const double lambda = lambda_start + (lambda_end - lambda_start) * i / num_steps;
    times[i] = InverseLambda(lambda);
  }
  times.front() = t_start;  // exact ends, as DPM-Solver's linspace endpoints
  times.back() = t_end;
  return times;
}

}  // namespace g2dp
