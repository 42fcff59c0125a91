// Confidence intervals for suite scores and for differences between variants, by the percentile
// bootstrap over scenarios (docs/DESIGN.md section 7).
//
// A suite score is a mean over scenarios, m = (1/n) sum_i x_i. Its interval resamples the n
// scenario values with replacement B times (B = 2000), takes each resample's mean m*_b, and
// reports the (alpha/2, 1 - alpha/2) quantiles of {m*_b} (alpha = 0.05: a 95 % interval).
//
// A delta between two variants run on the same scenarios (same seed) is *paired*: the bootstrap
// resamples the per-scenario differences d_i = y_i - x_i, so that scenario difficulty, which both
// variants share, cancels. A delta is called a difference only when its interval excludes 0.
//
// Resampling draws come from a generator seeded by `seed` alone, so a table is the same on every
// machine and run. Quantiles are the order statistics at floor(q (B - 1)) (no interpolation).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace g2dp {

struct BootstrapOptions {
  int resamples = 2000;
  double level = 0.95;  // two-sided coverage
  std::uint64_t seed = 20261218;
};

struct Interval {
  double estimate = 0.0;  // the statistic on the data itself (the mean, or the mean difference)
  double low = 0.0;
  double high = 0.0;
  int n = 0;  // values (scenarios) it is computed over

  // True when the interval lies strictly on one side of 0.
  bool ExcludesZero() const { return low > 0.0 || high < 0.0; }
  double half_width() const { return 0.5 * (high - low); }
};

// Percentile-bootstrap interval of the mean of `values`. Throws std::invalid_argument on empty
// input or bad options (resamples < 1, level outside (0, 1)).
Interval BootstrapMean(const std::vector<double>& values, const BootstrapOptions& options = {});

// Paired interval of mean(after - before): `before` and `after` hold one value per scenario in
// the same order. Throws std::invalid_argument when their sizes differ or they are empty.
Interval PairedBootstrapDelta(const std::vector<double>& before, const std::vector<double>& after,
                              const BootstrapOptions& options = {});

// "80.78 [78.10, 83.22]" (scaled by `scale`, 2 decimals); with `signed_values` "+1.21 [-0.40,
// +2.98]", and a trailing " *" when the interval excludes 0.
std::string FormatInterval(const Interval& interval, double scale = 1.0,
                           bool signed_values = false);

// The q-quantile (q in [0, 1]) of `values` by linear interpolation between order statistics
// (numpy's default): x_(floor(h)) + (h - floor(h)) (x_(floor(h)+1) - x_(floor(h))), h = q (n - 1).
// Throws std::invalid_argument on empty input or q outside [0, 1].
double Quantile(std::vector<double> values, double q);

// "planner ms per call: median 19.70, p90 24.10, max 61.20 over 12345 calls, 2 workers"; "planner
// ms per call: no calls" when `call_ms` is empty.
std::string PlannerLatencyLine(const std::vector<double>& call_ms, int workers);

}  // namespace g2dp
