// Savitzky-Golay filtering against analytic values: a least-squares polynomial of degree <= order
// is reproduced exactly, the classic 5-point coefficients, and the half-sample shift of the even
// window 8.
#include "core/savitzky_golay.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/geometry.h"

namespace g2dp {
namespace {

std::vector<double> Sample(int n, double delta, double (*f)(double)) {
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = f(i * delta);
  return x;
}

TEST(SavitzkyGolayTest, QuadraticIsExactForOddWindows) {
  const double delta = 0.1;
  auto f = [](double t) { return 1.0 - 2.0 * t + 3.0 * t * t; };
  const std::vector<double> x = Sample(40, delta, f);
  const std::vector<double> d1 = SavitzkyGolayFilter(x, 15, 2, 1, delta);
  const std::vector<double> d1w5 = SavitzkyGolayFilter(x, 5, 2, 1, delta);
  for (int i = 0; i < 40; ++i) {
    EXPECT_NEAR(d1[i], -2.0 + 6.0 * i * delta, 1e-9) << i;
    EXPECT_NEAR(d1w5[i], -2.0 + 6.0 * i * delta, 1e-9) << i;
  }
}

TEST(SavitzkyGolayTest, CubicSecondDerivativeIsExact) {
  const double delta = 0.1;
  auto f = [](double t) { return 0.5 * t * t * t - t * t + 4.0; };
  const std::vector<double> d2 = SavitzkyGolayFilter(Sample(30, delta, f), 5, 3, 2, delta);
  for (int i = 0; i < 30; ++i) EXPECT_NEAR(d2[i], 3.0 * i * delta - 2.0, 1e-8) << i;
}

TEST(SavitzkyGolayTest, FivePointSmoothingCoefficients) {
  std::vector<double> impulse(21, 0.0);
  impulse[10] = 1.0;
  const std::vector<double> y = SavitzkyGolayFilter(impulse, 5, 2);
  EXPECT_NEAR(y[10], 17.0 / 35.0, 1e-14);
  EXPECT_NEAR(y[9], 12.0 / 35.0, 1e-14);
  EXPECT_NEAR(y[11], 12.0 / 35.0, 1e-14);
  EXPECT_NEAR(y[8], -3.0 / 35.0, 1e-14);
  EXPECT_NEAR(y[12], -3.0 / 35.0, 1e-14);
  EXPECT_NEAR(y[7], 0.0, 1e-14);
}

TEST(SavitzkyGolayTest, EvenWindowShiftsInteriorByHalfASample) {
  // Window 8 on a line: interior i in [4, n-5] evaluates at i + 0.5; the polyfit edges at i.
  const int n = 20;
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = 2.0 * i + 1.0;
  const std::vector<double> y = SavitzkyGolayFilter(x, 8, 2);
  for (int i = 0; i < n; ++i) {
    const bool interior = i >= 4 && i <= n - 5;
    EXPECT_NEAR(y[i], 2.0 * (i + (interior ? 0.5 : 0.0)) + 1.0, 1e-11) << i;
  }
}

TEST(SavitzkyGolayTest, WindowClampedToLength) {
  // n = 6 < 8: every output comes from the single polyfit over all samples (quadratic exact).
  std::vector<double> x = {1, 4, 9, 16, 25, 36};
  const std::vector<double> y = SavitzkyGolayFilter(x, 8, 2);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(y[i], x[i], 1e-11);
}

TEST(SavitzkyGolayTest, RoundAndUnwrap) {
  EXPECT_EQ(Round8(1.000000004), 1.0);
  EXPECT_EQ(Round8(1.000000006), 1.00000001);
  EXPECT_EQ(Round8(-2.5e-9), -0.0);
  const std::vector<double> u = UnwrapAngles({3.0, -3.0, -2.9, 3.1});
  EXPECT_NEAR(u[1], -3.0 + 2 * kPi, 1e-12);
  EXPECT_NEAR(u[2], -2.9 + 2 * kPi, 1e-12);
  EXPECT_NEAR(u[3], 3.1, 1e-12);
}

TEST(SavitzkyGolayTest, ReproducesQuadraticAndSlopeForWindows5And8And15) {
  std::vector<double> x;
  for (int i = 0; i < 40; ++i) x.push_back(0.5 * i * i - 3.0 * i + 2.0);
  for (int window : {5, 8, 15}) {
    const std::vector<double> smooth = SavitzkyGolayFilter(x, window, 2, 0, 1.0);
    const std::vector<double> deriv = SavitzkyGolayFilter(x, window, 2, 1, 0.1);
    for (int i = 0; i < 40; ++i) {
      // Even windows evaluate half a sample later in the interior (scipy's convention).
      const bool shifted = window % 2 == 0 && i >= window / 2 && i < 40 - window / 2;
      const double t = shifted ? i + 0.5 : i;
      EXPECT_NEAR(smooth[i], 0.5 * t * t - 3.0 * t + 2.0, 1e-8) << window << " " << i;
      EXPECT_NEAR(deriv[i], (t - 3.0) / 0.1, 1e-7) << window << " " << i;
    }
  }
}

}  // namespace
}  // namespace g2dp
