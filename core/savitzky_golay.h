// Savitzky-Golay filtering exactly as scipy.signal.savgol_filter(x, window, order, deriv, delta,
// mode='interp') computes it (nuplan_metrics.md 2.8):
//   interior i in [h, n-1-h], h = window / 2: the least-squares polynomial of degree `order`
//     through samples x[i - (window-1)/2 .. i - (window-1)/2 + window - 1] (local t = 0..W-1),
//     its deriv-th derivative evaluated at t = (W-1)/2 (so an even window evaluates half a sample
//     ahead: window 8 uses x[i-3..i+4] at t = 3.5), divided by delta^deriv;
//   edges: the polynomial fitted to the first (last) W samples evaluated at t = 0..h-1
//     (t = W-h..W-1), as np.polyfit does, overwriting the interior values.
// The window is clamped to n and the order to window - 1 (scipy would raise instead).
#pragma once

#include <vector>

namespace g2dp {

// out must hold n values; x and out may not alias.
void SavitzkyGolayFilter(const double* x, int n, int window, int order, int deriv, double delta,
                         double* out);
std::vector<double> SavitzkyGolayFilter(const std::vector<double>& x, int window, int order,
                                        int deriv = 0, double delta = 1.0);

// numpy's round(x, 8): rint(x * 1e8) / 1e8 (ties to even).
double Round8(double x);

// np.unwrap for angles: h_j - 2 pi sum_{l <= j} round((h_l - h_{l-1}) / 2 pi).
std::vector<double> UnwrapAngles(const std::vector<double>& headings);

}  // namespace g2dp
