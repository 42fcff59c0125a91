#include "diffusion/gaussian_denoiser.h"

#include <cmath>
#include <stdexcept>

namespace g2dp {

GaussianDenoiser::GaussianDenoiser(std::vector<double> mean, std::vector<double> stddev,
                                   const NoiseSchedule& schedule)
    : mean_(std::move(mean)), stddev_(std::move(stddev)), schedule_(schedule) {
  if (mean_.size() != stddev_.size() || mean_.empty() || mean_.size() % 4 != 0) {
    throw std::invalid_argument("GaussianDenoiser: mean and stddev need the same P x 4 size");
  }
  const int64_t poses = static_cast<int64_t>(mean_.size() / 4);
  auto to_tensor = [poses](const std::vector<double>& v) {
    return torch::tensor(v, torch::kFloat64).reshape({1, poses, 4});
  };
  mean_tensor_ = to_tensor(mean_);
  var_tensor_ = to_tensor(stddev_).square();
}

torch::Tensor GaussianDenoiser::PredictX0(const torch::Tensor& x_t, double t) {
  ++num_calls_;
  const double alpha = schedule_.Alpha(t);
  const double sigma = schedule_.Sigma(t);
  const torch::Tensor x = x_t.to(torch::kFloat64);
  const torch::Tensor gain = alpha * var_tensor_ / (alpha * alpha * var_tensor_ + sigma * sigma);
  return (mean_tensor_ + gain * (x - alpha * mean_tensor_)).to(x_t.scalar_type());
}

double GaussianDenoiser::Transport(int index, double x, double t_from, double t_to) const {
  auto scale = [this, index](double t) {
    const double a = t > 0.0 ? schedule_.Alpha(t) : 1.0;
    const double s = t > 0.0 ? schedule_.Sigma(t) : 0.0;
    return std::make_pair(a, std::sqrt(a * a * stddev_[index] * stddev_[index] + s * s));
  };
  const auto [a_from, n_from] = scale(t_from);
  const auto [a_to, n_to] = scale(t_to);
  const double standardised = (x - a_from * mean_[index]) / n_from;
  return a_to * mean_[index] + n_to * standardised;
}

}  // namespace g2dp
