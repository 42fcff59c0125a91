// PackedLinear: the packed kernel against torch::linear over row counts around its blocks and
// output widths around its panels, row independence (a row's result is the same in any batch),
// repacking after the weights change, and the exact fallbacks (autograd on, too many rows).
#include "diffusion/packed_linear.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

namespace g2dp {
namespace {

PackedLinear RandomLayer(int64_t in, int64_t out) {
  torch::manual_seed(7);
  PackedLinear layer(in, out);
  torch::NoGradGuard no_grad;
  layer->bias.normal_(0.0, 1.0);
  return layer;
}

TEST(PackedLinearTest, MatchesTorchLinearAcrossBlocksAndPanels) {
  if (!PackedLinearImpl::Supported()) GTEST_SKIP() << "no AVX2 / FMA on this CPU";
  torch::NoGradGuard no_grad;
  for (int64_t in : {1, 7, 128}) {
    for (int64_t out : {5, 16, 17, 40}) {
      PackedLinear layer = RandomLayer(in, out);
      for (int64_t rows : {1, 5, 6, 7, 13, 32}) {
        const torch::Tensor x = torch::randn({1, rows, in});
        const torch::Tensor y = layer->forward(x);
        const torch::Tensor expected = torch::linear(x, layer->weight, layer->bias);
        ASSERT_EQ(y.sizes(), expected.sizes());
        EXPECT_TRUE(torch::allclose(y, expected, 1e-5, 1e-5))
            << in << " -> " << out << ", " << rows << " rows: max error "
            << (y - expected).abs().max().item<float>();
      }
    }
  }
}

TEST(PackedLinearTest, ARowsResultDoesNotDependOnTheBatch) {
  if (!PackedLinearImpl::Supported()) GTEST_SKIP() << "no AVX2 / FMA on this CPU";
  torch::NoGradGuard no_grad;
  PackedLinear layer = RandomLayer(64, 48);
  const torch::Tensor x = torch::randn({13, 64});
  const torch::Tensor batch = layer->forward(x);
  for (int64_t r : {0, 5, 6, 12}) {
    EXPECT_TRUE(torch::equal(layer->forward(x.slice(0, r, r + 1)), batch.slice(0, r, r + 1))) << r;
  }
}

TEST(PackedLinearTest, RepacksWhenTheWeightsChange) {
  torch::NoGradGuard no_grad;
  PackedLinear layer = RandomLayer(32, 20);
  const torch::Tensor x = torch::randn({3, 32});
  const torch::Tensor before = layer->forward(x);
  layer->weight.mul_(2.0);  // in place, as an optimizer step or a checkpoint load
  layer->bias.zero_();
  const torch::Tensor after = layer->forward(x);
  EXPECT_TRUE(torch::allclose(after, torch::linear(x, layer->weight, layer->bias), 1e-5, 1e-5));
  EXPECT_FALSE(torch::allclose(after, before, 1e-3, 1e-3));
}

TEST(PackedLinearTest, FallsBackExactlyWithAutogradOrManyRows) {
  PackedLinear layer = RandomLayer(16, 24);
  const torch::Tensor x = torch::randn({4, 16}, torch::requires_grad());
  const torch::Tensor y = layer->forward(x);  // autograd on: the Linear's own forward
  EXPECT_TRUE(torch::equal(y, torch::linear(x, layer->weight, layer->bias)));
  y.sum().backward();
  ASSERT_TRUE(layer->weight.grad().defined());
  torch::NoGradGuard no_grad;
  const torch::Tensor many = torch::randn({PackedLinearImpl::kMaxRows + 1, 16});
  EXPECT_TRUE(torch::equal(layer->forward(many), torch::linear(many, layer->weight, layer->bias)));
}

}  // namespace
}  // namespace g2dp
