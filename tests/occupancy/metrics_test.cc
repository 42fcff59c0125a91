#include <gtest/gtest.h>

#include <vector>

#include "occupancy/occupancy_metrics.h"

namespace g2dp {
namespace {

TEST(OccupancyMetricsTest, KnownAnswers) {
  OccupancyMetrics metrics({1, 2}, 0.5, 100);
  // 2 slices of 4 cells. Slice 1: perfect. Slice 2: scores 0.9 (y=1), 0.6 (y=0), 0.4 (y=1), 0
  // (y=0).
  const std::vector<float> p = {1, 0, 0, 1, 0.9f, 0.6f, 0.4f, 0.0f};
  const std::vector<float> y = {1, 0, 0, 1, 1, 0, 1, 0};
  metrics.Add(p.data(), y.data(), 2, 4);
  const auto m = metrics.Compute();
  ASSERT_EQ(m.size(), 2u);
  EXPECT_DOUBLE_EQ(m[0].iou, 1.0);
  EXPECT_DOUBLE_EQ(m[0].average_precision, 1.0);
  EXPECT_DOUBLE_EQ(m[0].brier, 0.0);
  EXPECT_DOUBLE_EQ(m[1].time, 1.0);
  // Threshold 0.5: TP = 1 (0.9), FP = 1 (0.6), FN = 1 (0.4): IoU = 1/3.
  EXPECT_NEAR(m[1].iou, 1.0 / 3.0, 1e-12);
  // Ranking 0.9+ 0.6- 0.4+ 0-: AP = 1 * 0.5 + (2/3) * 0.5.
  EXPECT_NEAR(m[1].average_precision, 0.5 + 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(m[1].brier, (0.01 + 0.36 + 0.36 + 0.0) / 4.0, 1e-6);
  EXPECT_EQ(m[1].positives, 2);
  EXPECT_THROW(metrics.Add(p.data(), y.data(), 1, 4), std::invalid_argument);
}

}  // namespace
}  // namespace g2dp
