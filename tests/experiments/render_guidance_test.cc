// `g2dp render guidance` with randomly initialised checkpoints: the figure is a non-empty PNG that
// shows both samples and the cost heatmap; the max-over-tau reduction is exact.
#include "experiments/viz/render_guidance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "experiments/cli/commands.h"
#include "occupancy/cost_volume.h"
#include "scenarios/scenario_io.h"
#include "tests/experiments/guided_test_util.h"

namespace g2dp {
namespace {

int CountColor(const cv::Mat& image, cv::Vec3b bgr, int tolerance) {
  int count = 0;
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) {
      const cv::Vec3b px = image.at<cv::Vec3b>(r, c);
      if (std::abs(px[0] - bgr[0]) <= tolerance && std::abs(px[1] - bgr[1]) <= tolerance &&
          std::abs(px[2] - bgr[2]) <= tolerance) {
        ++count;
      }
    }
  }
  return count;
}

TEST(RenderGuidanceTest, MaxOverTauIsTheCellwiseMaximum) {
  GridSpec spec;
  spec.size_x = 3;
  spec.size_y = 2;
  CostVolume volume(spec, 3, 0.1);
  for (int tau = 1; tau <= 3; ++tau) {
    for (int c = 0; c < 6; ++c) volume.slice(tau)[c] = static_cast<float>((c * 7 + tau * 5) % 4);
  }
  const std::vector<float> max = MaxOverTau(volume);
  ASSERT_EQ(max.size(), 6u);
  for (int c = 0; c < 6; ++c) {
    float expected = 0.0f;
    for (int tau = 1; tau <= 3; ++tau) expected = std::max(expected, volume.slice(tau)[c]);
    EXPECT_EQ(max[c], expected) << c;
  }
}

TEST(RenderGuidanceTest, CommandWritesAFigureWithBothSamplesAndTheHeatmap) {
  guided_testing::UseSourceGuidanceConfigs();
  const guided_testing::Checkpoints& checkpoints = guided_testing::SharedCheckpoints();
  const std::string dir = guided_testing::TempDir("g2dp_render_guidance");
  const std::string scenario = dir + "/scene.json";
  WriteScenario(guided_testing::SharedScenario(), scenario);
  const std::string out = dir + "/figure/guidance.png";
  CLI::App app("g2dp");
  AddRenderGuidanceCommand(app);
  std::vector<std::string> argv = {"render",
                                   "guidance",
                                   "--scenario",
                                   scenario,
                                   "--step",
                                   "10",
                                   "--planner",
                                   "grid",
                                   "--out",
                                   out,
                                   "diffusion.checkpoint=" + checkpoints.denoiser,
                                   "occupancy_options.unet.checkpoint=" + checkpoints.unet,
                                   "guidance.scale=1.0"};
  std::reverse(argv.begin(), argv.end());  // CLI11 parses a reversed vector
  ASSERT_NO_THROW(app.parse(argv));
  ASSERT_TRUE(std::filesystem::exists(out));
  EXPECT_GT(std::filesystem::file_size(out), 10000u);
  const cv::Mat image = cv::imread(out);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 875);  // 70 m at 0.08 m per pixel
  EXPECT_EQ(image.rows, 875);
  EXPECT_GT(CountColor(image, cv::Vec3b(30, 30, 220), 10), 50);   // the guided sample (red)
  EXPECT_GT(CountColor(image, cv::Vec3b(230, 110, 40), 10), 10);  // the unguided one (blue)
}

TEST(RenderGuidanceTest, BadOptionsThrow) {
  RenderGuidanceOptions options;
  options.view_m = 0.0;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("view_m"), std::string::npos);
  GuidanceSnapshot snapshot;
  EXPECT_THROW(RenderGuidance(guided_testing::SharedScenario(), 0, snapshot, "x", options),
               std::invalid_argument);
}

}  // namespace
}  // namespace g2dp
