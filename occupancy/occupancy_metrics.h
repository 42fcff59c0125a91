// Occupancy-prediction metrics per horizon, accumulated over many (prediction, label) pairs with
// binary labels y in {0, 1} and predictions p in [0, 1], over every cell of the grid:
//   IoU@0.5 = TP / (TP + FP + FN) with predicted occupied iff p >= 0.5, summed over all samples;
//   AP      = sum_k P_k (R_k - R_{k-1}) over thresholds k descending, precision P and recall R from
//             a `bins`-bin histogram of p (ties within a bin share one threshold);
//   Brier   = mean (p - y)^2.
#pragma once

#include <cstdint>
#include <vector>

namespace g2dp {

struct HorizonMetrics {
  int tau = 0;        // slice index (1-based)
  double time = 0.0;  // s
  double iou = 0.0;
  double average_precision = 0.0;
  double brier = 0.0;
  std::int64_t positives = 0;
  std::int64_t cells = 0;
};

class OccupancyMetrics {
 public:
  // Horizons as 1-based slice indices; slice_dt converts them to seconds.
  OccupancyMetrics(std::vector<int> horizons, double slice_dt, int bins = 1000);

  // One sample: `prediction` and `label` hold num_slices * cells values (CostVolume layout).
  void Add(const float* prediction, const float* label, int num_slices, int cells);
  std::vector<HorizonMetrics> Compute() const;
  const std::vector<int>& horizons() const { return horizons_; }

 private:
  struct Accumulator {
    std::vector<std::int64_t> positive_hist, negative_hist;
    std::int64_t tp = 0, fp = 0, fn = 0, positives = 0, cells = 0;
    double squared_error = 0.0;
  };
  std::vector<int> horizons_;
  double slice_dt_;
  int bins_;
  std::vector<Accumulator> accumulators_;
};

}  // namespace g2dp
