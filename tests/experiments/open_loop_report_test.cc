#include "experiments/report/open_loop_report.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace g2dp {
namespace {

OpenLoopModel Constant(const std::string& label, int frames, int poses, double d) {
  return {label, std::vector<std::vector<double>>(frames, std::vector<double>(poses, d))};
}

TEST(OpenLoopReportTest, KnownAnswerWithPairedDeltas) {
  OpenLoopModel growing{"long", {}};
  for (int f = 0; f < 4; ++f) {
    std::vector<double> row;
    for (int k = 1; k <= 20; ++k) row.push_back(0.1 * k);  // d_k = 0.1 k
    growing.displacements.push_back(row);
  }
  const std::string table =
      OpenLoopTable({Constant("short", 4, 10, 1.0), growing}, {1.0, 2.0}, 0.1);
  const std::string expected =
      "| model (4 frames) | ADE 1 s | FDE 1 s | ADE 2 s | FDE 2 s |\n"
      "|---|---:|---:|---:|---:|\n"
      "| short | 1.00 [1.00, 1.00] | 1.00 [1.00, 1.00] | - | - |\n"
      "| long | 0.55 [0.55, 0.55] | 1.00 [1.00, 1.00] | 1.05 [1.05, 1.05] | 2.00 [2.00, 2.00] |\n"
      "\n"
      "| minus short | ADE 1 s | FDE 1 s | ADE 2 s | FDE 2 s |\n"
      "|---|---:|---:|---:|---:|\n"
      "| long | -0.45 [-0.45, -0.45] * | +0.00 [+0.00, +0.00] | - | - |\n";
  EXPECT_EQ(table, expected);
}

TEST(OpenLoopReportTest, BadInputIsNamed) {
  const OpenLoopModel a = Constant("a", 3, 30, 1.0);
  try {
    OpenLoopTable({a, Constant("b", 2, 30, 1.0)}, {1.0});
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("model 'b' has 2 frames"), std::string::npos) << e.what();
  }
  try {
    OpenLoopTable({a}, {0.15});
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("horizon 0.15 s"), std::string::npos) << e.what();
  }
  EXPECT_THROW(OpenLoopTable({}, {1.0}), std::invalid_argument);
}

// The poses of a horizon, as the table and `eval denoiser --out` count them: whole 0.1 s poses
// only (0.3 / 0.1 is not exactly 3 in floating point, and still 3 poses).
TEST(OpenLoopReportTest, HorizonPosesCountsWholePoses) {
  EXPECT_EQ(HorizonPoses(0.1), 1);
  EXPECT_EQ(HorizonPoses(0.3), 3);
  EXPECT_EQ(HorizonPoses(3.0), 30);
  EXPECT_EQ(HorizonPoses(8.0), 80);
  EXPECT_EQ(HorizonPoses(1.0, 0.5), 2);
  for (double bad : {0.0, -1.0, 0.15, 0.04}) {
    try {
      HorizonPoses(bad);
      ADD_FAILURE() << bad << " s was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("not a positive whole number"), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace g2dp
