// Savitzky-Golay coefficients by least squares over the window, cached per (window, order,
// deriv) (see savitzky_golay.h).
#include "core/savitzky_golay.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "core/geometry.h"

namespace g2dp {
namespace {

// Rows 0..W-1: weights giving the deriv-th derivative (delta = 1) of the window's least-squares
// polynomial at local t = row; row W: at t = (W-1)/2.
struct Coefficients {
  int window = 0, order = 0, deriv = 0;
  Eigen::MatrixXd rows;
};

Eigen::MatrixXd ComputeRows(int window, int order, int deriv) {
  const double center = 0.5 * (window - 1);
  Eigen::MatrixXd vandermonde(window, order + 1);
  for (int j = 0; j < window; ++j) {
    const double u = j - center;
    double power = 1.0;
    for (int m = 0; m <= order; ++m) {
      vandermonde(j, m) = power;
      power *= u;
    }
  }
  // pinv(V) = (V^T V)^-1 V^T through a column-pivoting QR of V (full column rank).
  const Eigen::MatrixXd pinv =
      vandermonde.colPivHouseholderQr().solve(Eigen::MatrixXd::Identity(window, window));
  Eigen::MatrixXd rows(window + 1, window);
  for (int r = 0; r <= window; ++r) {
    const double u = r < window ? r - center : 0.0;
    Eigen::RowVectorXd e = Eigen::RowVectorXd::Zero(order + 1);
    for (int m = deriv; m <= order; ++m) {
      double factor = 1.0;
      for (int q = 0; q < deriv; ++q) factor *= (m - q);
      e(m) = factor * std::pow(u, m - deriv);
    }
    rows.row(r) = e * pinv;
  }
  return rows;
}

const Eigen::MatrixXd& CachedRows(int window, int order, int deriv) {
  thread_local std::vector<Coefficients> cache;
  for (const Coefficients& c : cache) {
    if (c.window == window && c.order == order && c.deriv == deriv) return c.rows;
  }
  cache.push_back({window, order, deriv, ComputeRows(window, order, deriv)});
  return cache.back().rows;
}

double Dot(const Eigen::MatrixXd& rows, int row, const double* x) {
  double sum = 0.0;
  for (int j = 0; j < rows.cols(); ++j) sum += rows(row, j) * x[j];
  return sum;
}

}  // namespace

void SavitzkyGolayFilter(const double* x, int n, int window, int order, int deriv, double delta,
                         double* out) {
  if (n <= 0) return;
  window = std::min(window, n);
  order = std::min(order, window - 1);
  if (deriv > order) {
    std::fill(out, out + n, 0.0);
    return;
  }
  const Eigen::MatrixXd& rows = CachedRows(window, order, deriv);
  const double scale = 1.0 / std::pow(delta, deriv);
  const int h = window / 2;
  const int back = (window - 1) / 2;
  for (int i = h; i <= n - 1 - h; ++i) out[i] = scale * Dot(rows, window, x + i - back);
  for (int t = 0; t < h; ++t) out[t] = scale * Dot(rows, t, x);
  for (int t = window - h; t < window; ++t) {
    out[n - window + t] = scale * Dot(rows, t, x + n - window);
  }
}

std::vector<double> SavitzkyGolayFilter(const std::vector<double>& x, int window, int order,
                                        int deriv, double delta) {
  std::vector<double> out(x.size());
  SavitzkyGolayFilter(x.data(), static_cast<int>(x.size()), window, order, deriv, delta,
                      out.data());
  return out;
}

double Round8(double x) { return std::nearbyint(x * 1e8) / 1e8; }

std::vector<double> UnwrapAngles(const std::vector<double>& headings) {
  std::vector<double> out(headings.size());
  double adjust = 0.0;
  for (size_t j = 0; j < headings.size(); ++j) {
    if (j > 0) adjust += std::nearbyint((headings[j] - headings[j - 1]) / (2.0 * kPi));
    out[j] = headings[j] - 2.0 * kPi * adjust;
  }
  return out;
}

}  // namespace g2dp
