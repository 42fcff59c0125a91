// The U-Net's sparse stem (occupancy/unet_stem.h) against LibTorch's relu(conv2d(stride 2,
// padding 1)): equal within float rounding on sparse and dense planes, odd and even grids, output
// counts that fill and that do not fill an AVX register; NaN inputs reach the output.
#include "occupancy/unet_stem.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <tuple>
#include <vector>

namespace g2dp {
namespace {

std::vector<float> Values(const torch::Tensor& t) {
  const torch::Tensor c = t.contiguous();
  return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}

// Planes zero except on a few rectangles, as the BEV rasters are.
torch::Tensor SparsePlanes(int planes, int h, int w, uint64_t seed) {
  torch::manual_seed(seed);
  torch::Tensor x = torch::zeros({1, planes, h, w});
  for (int c = 0; c < planes; ++c) {
    const int y0 = static_cast<int>(torch::randint(0, h - 3, {1}).item<int64_t>());
    const int x0 = static_cast<int>(torch::randint(0, w - 5, {1}).item<int64_t>());
    x.index({0, c, torch::indexing::Slice(y0, y0 + 3), torch::indexing::Slice(x0, x0 + 5)}) =
        torch::randn({3, 5});
  }
  x.index_put_({0, 0, h - 1, w - 1}, 2.0f);  // the last row and column feed one output each
  x.index_put_({0, 0, 0, 0}, -1.0f);
  return x;
}

// Max |sparse stem - LibTorch| over the outputs, and the output count checked.
float MaxAbsDifference(const torch::Tensor& x, int outputs, uint64_t seed) {
  torch::manual_seed(seed);
  auto conv =
      torch::nn::Conv2d(torch::nn::Conv2dOptions(x.size(1), outputs, 3).stride(2).padding(1));
  torch::NoGradGuard no_grad;
  const torch::Tensor reference = torch::relu(conv->forward(x));
  UNetStem stem(outputs, static_cast<int>(x.size(1)), Values(conv->weight), Values(conv->bias));
  std::vector<float> out(reference.numel());
  stem.Run(x.data_ptr<float>(), static_cast<int>(x.size(2)), static_cast<int>(x.size(3)),
           out.data());
  const std::vector<float> expected = Values(reference);
  float worst = 0.0f;
  for (size_t i = 0; i < out.size(); ++i) worst = std::max(worst, std::abs(out[i] - expected[i]));
  return worst;
}

class UNetStemTest : public ::testing::TestWithParam<std::tuple<int, int, int>> {};

TEST_P(UNetStemTest, MatchesLibTorch) {
  const auto [outputs, h, w] = GetParam();
  if (!UNetStem::Supported(outputs)) GTEST_SKIP() << "no AVX2/FMA: LibTorch's stem runs";
  EXPECT_LT(MaxAbsDifference(SparsePlanes(7, h, w, 1), outputs, 2), 1e-5f);
  EXPECT_LT(MaxAbsDifference(torch::randn({1, 7, h, w}), outputs, 3), 1e-5f);
}

INSTANTIATE_TEST_SUITE_P(OutputsAndSizes, UNetStemTest,
                         ::testing::Combine(::testing::Values(8, 5, 12), ::testing::Values(16, 17),
                                            ::testing::Values(24, 13)));

TEST(UNetStemTest, NanInputsReachTheOutput) {
  if (!UNetStem::Supported(8)) GTEST_SKIP() << "no AVX2/FMA";
  torch::Tensor x = torch::zeros({1, 2, 10, 12});
  x.index_put_({0, 1, 4, 6}, std::nanf(""));
  UNetStem stem(8, 2, std::vector<float>(8 * 2 * 9, 0.5f), std::vector<float>(8, 0.0f));
  std::vector<float> out(8 * 5 * 6);
  stem.Run(x.data_ptr<float>(), 10, 12, out.data());
  // Input (4, 6) feeds output (2, 3) only (even row and column: the centre tap).
  for (int o = 0; o < 8; ++o) {
    for (int p = 0; p < 30; ++p) {
      EXPECT_EQ(std::isnan(out[o * 30 + p]), p == 2 * 6 + 3) << "output " << o << " cell " << p;
    }
  }
}

TEST(UNetStemTest, RejectsMismatchedShapes) {
  EXPECT_THROW(UNetStem(8, 2, std::vector<float>(8 * 2 * 9 - 1), std::vector<float>(8)),
               std::invalid_argument);
  EXPECT_THROW(UNetStem(8, 2, std::vector<float>(8 * 2 * 9), std::vector<float>(7)),
               std::invalid_argument);
  EXPECT_THROW(UNetStem(65, 1, std::vector<float>(65 * 9), std::vector<float>(65)),
               std::invalid_argument);
  EXPECT_FALSE(UNetStem::Supported(65));
}

}  // namespace
}  // namespace g2dp
