// Bootstrap intervals (see statistics.h).
#include "experiments/report/statistics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

namespace g2dp {
namespace {

void Validate(const std::vector<double>& values, const BootstrapOptions& options) {
  if (values.empty()) throw std::invalid_argument("bootstrap: no values");
  if (options.resamples < 1) {
    throw std::invalid_argument("bootstrap: resamples must be >= 1, got " +
                                std::to_string(options.resamples));
  }
  if (!(options.level > 0.0 && options.level < 1.0)) {
    throw std::invalid_argument("bootstrap: level must be in (0, 1), got " +
                                std::to_string(options.level));
  }
}

double Mean(const std::vector<double>& values) {
  double sum = 0.0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

// An index in [0, n) from one 64-bit draw (multiply-shift: unbiased enough for n << 2^32, and the
// same on every standard library, unlike std::uniform_int_distribution).
size_t Index(std::uint64_t draw, size_t n) {
  return static_cast<size_t>((static_cast<unsigned __int128>(draw) * n) >> 64);
}

}  // namespace

Interval BootstrapMean(const std::vector<double>& values, const BootstrapOptions& options) {
  Validate(values, options);
  const size_t n = values.size();
  std::mt19937_64 rng(options.seed);
  std::vector<double> means(options.resamples);
  for (double& mean : means) {
    double sum = 0.0;
    for (size_t i = 0; i < n; ++i) sum += values[Index(rng(), n)];
    mean = sum / static_cast<double>(n);
  }
  std::sort(means.begin(), means.end());
  const double alpha = 1.0 - options.level;
  const auto quantile = [&means](double q) {
    return means[static_cast<size_t>(std::floor(q * static_cast<double>(means.size() - 1)))];
  };
  Interval interval;
  interval.estimate = Mean(values);
  interval.low = quantile(alpha / 2.0);
  interval.high = quantile(1.0 - alpha / 2.0);
  interval.n = static_cast<int>(n);
  return interval;
}

Interval PairedBootstrapDelta(const std::vector<double>& before, const std::vector<double>& after,
                              const BootstrapOptions& options) {
  if (before.size() != after.size()) {
    throw std::invalid_argument("paired bootstrap: " + std::to_string(before.size()) + " and " +
                                std::to_string(after.size()) + " values are not paired");
  }
  std::vector<double> differences(before.size());
  for (size_t i = 0; i < before.size(); ++i) differences[i] = after[i] - before[i];
  return BootstrapMean(differences, options);
}

std::string FormatInterval(const Interval& interval, double scale, bool signed_values) {
  const char* pattern = signed_values ? "%+.2f [%+.2f, %+.2f]" : "%.2f [%.2f, %.2f]";
  char buffer[96];
  std::snprintf(buffer, sizeof(buffer), pattern, scale * interval.estimate, scale * interval.low,
                scale * interval.high);
  std::string text = buffer;
  if (signed_values && interval.ExcludesZero()) text += " *";
  return text;
}

namespace {

// The q-quantile of non-empty, sorted `values` (see Quantile).
double SortedQuantile(const std::vector<double>& values, double q) {
  const double h = q * static_cast<double>(values.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

}  // namespace

double Quantile(std::vector<double> values, double q) {
  if (values.empty()) throw std::invalid_argument("Quantile: no values");
  if (!(q >= 0.0 && q <= 1.0)) throw std::invalid_argument("Quantile: q must be in [0, 1]");
  std::sort(values.begin(), values.end());
  return SortedQuantile(values, q);
}

std::string PlannerLatencyLine(const std::vector<double>& call_ms, int workers) {
  if (call_ms.empty()) return "planner ms per call: no calls";
  std::vector<double> sorted = call_ms;
  std::sort(sorted.begin(), sorted.end());
  char buffer[160];
  std::snprintf(buffer, sizeof(buffer),
                "planner ms per call: median %.2f, p90 %.2f, max %.2f over %zu calls, %d workers",
                SortedQuantile(sorted, 0.5), SortedQuantile(sorted, 0.9), sorted.back(),
                call_ms.size(), workers);
  return buffer;
}

}  // namespace g2dp
