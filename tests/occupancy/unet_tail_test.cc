// The fused full-resolution stage of the U-Net (occupancy/unet_tail.h) with the sparse stem
// (occupancy/unet_stem.h) against LibTorch's operators: same probabilities within float rounding,
// on sparse and dense inputs, odd and even grids, with and without the input skip and the cv_prior.
#include "occupancy/unet_tail.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <tuple>
#include <vector>

#include "occupancy/unet_model.h"

namespace g2dp {
namespace {

// Random BEV-like input: planes zero except on a few rectangles (agents, lanes), the p_cv planes
// holding probabilities in [0, 1] with exact zeros, values at eps and some just above it.
torch::Tensor SparseInput(int planes, int h, int w, uint64_t seed) {
  torch::manual_seed(seed);
  torch::Tensor x = torch::zeros({1, planes, h, w});
  for (int c = 0; c < planes; ++c) {
    for (int box = 0; box < 3; ++box) {
      const int y0 = static_cast<int>(torch::randint(0, h - 4, {1}).item<int64_t>());
      const int x0 = static_cast<int>(torch::randint(0, w - 4, {1}).item<int64_t>());
      x.index({0, c, torch::indexing::Slice(y0, y0 + 4), torch::indexing::Slice(x0, x0 + 5)}) =
          torch::rand({4, 5});
    }
  }
  x.index_put_({0, planes - 1, 0, 0}, static_cast<float>(kCvPriorEps));
  x.index_put_({0, planes - 1, 0, 1}, static_cast<float>(kCvPriorEps) * 1.5f);
  x.index_put_({0, planes - 2, h - 1, w - 1}, 1.0f);  // clamped to 1 - eps
  return x;
}

float MaxAbsDifference(UNet& net, const torch::Tensor& x) {
  const int64_t n = net->forward(x).numel();
  std::vector<float> fused(n), reference(n);
  UNetImpl::SetFusedTail(true);
  net->Probabilities(x, fused.data());
  UNetImpl::SetFusedTail(false);
  UNetImpl::SetSparseStem(false);
  net->Probabilities(x, reference.data());
  UNetImpl::SetFusedTail(true);
  UNetImpl::SetSparseStem(true);
  float worst = 0.0f;
  for (int64_t i = 0; i < n; ++i) worst = std::max(worst, std::abs(fused[i] - reference[i]));
  return worst;
}

class UNetTailTest : public ::testing::TestWithParam<std::tuple<bool, bool, int, int>> {};

TEST_P(UNetTailTest, MatchesLibTorch) {
  if (!UNetTail::Supported(22)) GTEST_SKIP() << "no AVX2/FMA: the LibTorch path is the only one";
  const auto [input_skip, cv_prior, h, w] = GetParam();
  constexpr int kSlices = 10, kRasterPlanes = 12;
  UNetOptions options;
  options.input_skip = input_skip;
  options.cv_prior = cv_prior;
  const int planes = kRasterPlanes + (cv_prior ? kSlices : 0);
  torch::manual_seed(3);
  UNet net(planes, kSlices, options);
  // Non-zero head and skip weights (the cv_prior initialisation zeroes them), of a trained
  // network's size: logits within about +-20, so that float rounding stays near 1e-6.
  {
    torch::NoGradGuard no_grad;
    for (auto& p : net->parameters()) p.copy_(torch::randn_like(p) * 0.08);
  }
  net->eval();
  EXPECT_LT(MaxAbsDifference(net, SparseInput(planes, h, w, 11)), 2e-6f);
  EXPECT_LT(MaxAbsDifference(net, torch::rand({1, planes, h, w})), 2e-6f);
  // Weights changed in place after the first call: the fused stage follows them.
  {
    torch::NoGradGuard no_grad;
    for (auto& p : net->parameters()) p.mul_(-1.5);
  }
  EXPECT_LT(MaxAbsDifference(net, SparseInput(planes, h, w, 12)), 2e-6f);
}

INSTANTIATE_TEST_SUITE_P(SkipPriorAndSizes, UNetTailTest,
                         ::testing::Combine(::testing::Bool(), ::testing::Bool(),
                                            ::testing::Values(40, 37), ::testing::Values(48, 51)));

TEST(UNetTailTest, ProbabilitiesAreSigmoidOfForward) {
  UNetOptions options;
  options.cv_prior = true;
  UNet net(22, 10, options);
  net->eval();
  const torch::Tensor x = SparseInput(22, 24, 32, 5);
  std::vector<float> out(10 * 24 * 32);
  net->Probabilities(x, out.data());
  // The untrained cv_prior network reproduces the prior: O = clamp(p_cv, eps, 1 - eps).
  const torch::Tensor p_cv = x.narrow(1, 12, 10).clamp(kCvPriorEps, 1.0 - kCvPriorEps).flatten();
  for (int64_t i = 0; i < p_cv.numel(); i += 37) {
    EXPECT_NEAR(out[i], p_cv[i].item<float>(), 1e-6) << "at " << i;
  }
}

// Random tail weights and a frame: head [T, ceil(h / 2), ceil(w / 2)], x [C, h, w] sparse.
struct TailFrame {
  std::vector<float> head, x;
  UNetTail::Frame frame;
};

TailFrame RandomFrame(int slices, int planes, int h, int w, uint64_t seed) {
  TailFrame f;
  const torch::Tensor x = SparseInput(planes, h, w, seed).contiguous();
  f.x.assign(x.data_ptr<float>(), x.data_ptr<float>() + x.numel());
  const int hh = (h + 1) / 2, hw = (w + 1) / 2;
  const torch::Tensor head = torch::randn({slices, hh, hw}) * 3.0;
  f.head.assign(head.data_ptr<float>(), head.data_ptr<float>() + head.numel());
  f.frame = {f.head.data(), hh, hw, f.x.data(), h, w};
  return f;
}

// Regions computed in any order and any tiling give Run's values bit for bit, and write nothing
// outside themselves.
TEST(UNetTailTest, RegionsInAnyOrderEqualTheWholeFrameBitForBit) {
  if (!UNetTail::Supported(22)) GTEST_SKIP() << "no AVX2/FMA: the fused stage does not run";
  constexpr int kSlices = 10, kPlanes = 22, kH = 37, kW = 51;
  torch::manual_seed(4);
  const torch::Tensor weight = torch::randn({kSlices, kPlanes}) * 0.3;
  const torch::Tensor bias = torch::randn({kSlices});
  UNetTail tail(
      kSlices, kPlanes,
      std::vector<float>(weight.data_ptr<float>(), weight.data_ptr<float>() + weight.numel()),
      std::vector<float>(bias.data_ptr<float>(), bias.data_ptr<float>() + bias.numel()),
      kPlanes - kSlices, 1e-3f);
  const TailFrame f = RandomFrame(kSlices, kPlanes, kH, kW, 21);
  std::vector<float> whole(kSlices * kH * kW);
  tail.Run(f.head.data(), f.frame.head_h, f.frame.head_w, f.x.data(), kH, kW, whole.data());

  for (const int tile : {8, 16, 24}) {
    std::vector<UNetTail::Region> regions;
    for (int o = 0; o < kSlices; o += 8) {
      for (int y = 0; y < kH; y += tile) {
        for (int x = 0; x < kW; x += tile) {
          regions.push_back(
              {o, std::min(o + 8, kSlices), y, std::min(y + tile, kH), x, std::min(x + tile, kW)});
        }
      }
    }
    std::mt19937 rng(tile);
    std::shuffle(regions.begin(), regions.end(), rng);
    const float kUnwritten = -7.0f;
    std::vector<float> pieces(whole.size(), kUnwritten);
    UNetTail::Scratch scratch;
    tail.InitScratch(f.frame, &scratch);
    for (size_t r = 0; r < regions.size(); ++r) {
      tail.RunRegion(f.frame, regions[r], &scratch, pieces.data());
      if (r == 0) {  // only the first region is written
        const UNetTail::Region& g = regions[0];
        for (int o = 0; o < kSlices; ++o) {
          for (int y = 0; y < kH; ++y) {
            for (int x = 0; x < kW; ++x) {
              const bool inside = o >= g.o_begin && o < g.o_end && y >= g.y_begin && y < g.y_end &&
                                  x >= g.x_begin && x < g.x_end;
              const float v = pieces[(o * kH + y) * kW + x];
              ASSERT_EQ(v != kUnwritten, inside) << o << " " << y << " " << x;
            }
          }
        }
      }
    }
    ASSERT_EQ(std::memcmp(pieces.data(), whole.data(), whole.size() * sizeof(float)), 0)
        << "tile " << tile;
  }
}

TEST(UNetTailTest, RegionsOutsideTheFrameOrMisalignedAreRejected) {
  if (!UNetTail::Supported(12)) GTEST_SKIP() << "no AVX2/FMA: the fused stage does not run";
  UNetTail tail(10, 12, {}, {}, -1, 1e-3f);
  const TailFrame f = RandomFrame(10, 12, 20, 30, 3);
  UNetTail::Scratch scratch;
  tail.InitScratch(f.frame, &scratch);
  std::vector<float> out(10 * 20 * 30);
  EXPECT_NO_THROW(tail.RunRegion(f.frame, {0, 10, 0, 20, 24, 30}, &scratch, out.data()));
  EXPECT_THROW(tail.RunRegion(f.frame, {0, 10, 0, 20, 4, 16}, &scratch, out.data()),
               std::invalid_argument);  // starts inside a block of 8 columns
  EXPECT_THROW(tail.RunRegion(f.frame, {0, 10, 0, 20, 0, 12}, &scratch, out.data()),
               std::invalid_argument);  // ends inside one
  EXPECT_THROW(tail.RunRegion(f.frame, {0, 11, 0, 20, 0, 8}, &scratch, out.data()),
               std::invalid_argument);  // an eleventh slice
  EXPECT_THROW(tail.RunRegion(f.frame, {0, 10, 5, 5, 0, 8}, &scratch, out.data()),
               std::invalid_argument);  // empty
}

TEST(UNetTailTest, RejectsMismatchedShapes) {
  EXPECT_THROW(UNetTail(10, 12, std::vector<float>(10 * 11), std::vector<float>(10), -1, 1e-3f),
               std::invalid_argument);
  EXPECT_THROW(UNetTail(10, 12, {}, {}, 5, 1e-3f), std::invalid_argument);
  EXPECT_THROW(UNetTail(65, 60, {}, {}, -1, 1e-3f), std::invalid_argument);
  EXPECT_THROW(UNetTail(10, 65, {}, {}, -1, 1e-3f), std::invalid_argument);
  EXPECT_FALSE(UNetTail::Supported(65));
}

}  // namespace
}  // namespace g2dp
