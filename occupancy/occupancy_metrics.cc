#include "occupancy/occupancy_metrics.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace g2dp {

OccupancyMetrics::OccupancyMetrics(std::vector<int> horizons, double slice_dt, int bins)
    : horizons_(std::move(horizons)), slice_dt_(slice_dt), bins_(bins) {
  if (bins_ < 2) throw std::invalid_argument("OccupancyMetrics: bins must be >= 2");
  for (int tau : horizons_) {
    if (tau < 1)
      throw std::invalid_argument("OccupancyMetrics: horizon " + std::to_string(tau) + " < 1");
  }
  accumulators_.resize(horizons_.size());
  for (Accumulator& a : accumulators_) {
    a.positive_hist.assign(bins_, 0);
    a.negative_hist.assign(bins_, 0);
  }
}

void OccupancyMetrics::Add(const float* prediction, const float* label, int num_slices, int cells) {
  for (size_t h = 0; h < horizons_.size(); ++h) {
    const int tau = horizons_[h];
    if (tau > num_slices) {
      throw std::invalid_argument("OccupancyMetrics: horizon " + std::to_string(tau) +
                                  " beyond the " + std::to_string(num_slices) + " slices");
    }
    Accumulator& a = accumulators_[h];
    const float* p = prediction + static_cast<size_t>(tau - 1) * cells;
    const float* y = label + static_cast<size_t>(tau - 1) * cells;
    double se = 0.0;
    for (int c = 0; c < cells; ++c) {
      const float pc = std::clamp(p[c], 0.0f, 1.0f);
      const bool occupied = y[c] >= 0.5f;
      const int bin = std::min(bins_ - 1, static_cast<int>(pc * bins_));
      const bool predicted = pc >= 0.5f;
      if (occupied) {
        ++a.positive_hist[bin];
        ++a.positives;
        if (predicted)
          ++a.tp;
        else
          ++a.fn;
      } else {
        ++a.negative_hist[bin];
        if (predicted) ++a.fp;
      }
      const double e = pc - (occupied ? 1.0 : 0.0);
      se += e * e;
    }
    a.squared_error += se;
    a.cells += cells;
  }
}

std::vector<HorizonMetrics> OccupancyMetrics::Compute() const {
  std::vector<HorizonMetrics> out;
  for (size_t h = 0; h < horizons_.size(); ++h) {
    const Accumulator& a = accumulators_[h];
    HorizonMetrics m;
    m.tau = horizons_[h];
    m.time = m.tau * slice_dt_;
    m.positives = a.positives;
    m.cells = a.cells;
    const std::int64_t uni = a.tp + a.fp + a.fn;
    m.iou = uni > 0 ? static_cast<double>(a.tp) / uni : 1.0;
    m.brier = a.cells > 0 ? a.squared_error / a.cells : 0.0;
    double tp = 0.0, fp = 0.0, recall_prev = 0.0, ap = 0.0;
    if (a.positives > 0) {
      for (int b = bins_ - 1; b >= 0; --b) {
        tp += a.positive_hist[b];
        fp += a.negative_hist[b];
        if (tp + fp == 0.0) continue;
        const double recall = tp / a.positives;
        ap += (tp / (tp + fp)) * (recall - recall_prev);
        recall_prev = recall;
      }
    }
    m.average_precision = ap;
    out.push_back(m);
  }
  return out;
}

}  // namespace g2dp
