// SetBlasThreads reaches the OpenBLAS that LibTorch is linked against.
#include "core/blas_threads.h"

#include <dlfcn.h>
#include <gtest/gtest.h>
#include <torch/torch.h>

namespace g2dp {
namespace {

int OpenBlasThreads() {
  using GetFn = int (*)();
  auto get = reinterpret_cast<GetFn>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
  return get ? get() : -1;
}

TEST(BlasThreadsTest, SetsTheOpenBlasPoolWhenLoaded) {
  // A matrix product makes sure LibTorch's BLAS is loaded and initialised.
  const torch::Tensor p = torch::mm(torch::ones({64, 64}), torch::ones({64, 64}));
  ASSERT_FLOAT_EQ(p[0][0].item<float>(), 64.0f);
  if (OpenBlasThreads() < 0) GTEST_SKIP() << "LibTorch does not use OpenBLAS here";
  ASSERT_TRUE(SetBlasThreads(2));  // OpenBLAS caps this at the cores it was built for
  EXPECT_GE(OpenBlasThreads(), 1);
  EXPECT_LE(OpenBlasThreads(), 2);
  ASSERT_TRUE(SetBlasThreads(0));  // clamped to one thread
  EXPECT_EQ(OpenBlasThreads(), 1);
  EXPECT_EQ(torch::mm(torch::ones({8, 8}), torch::ones({8, 8}))[3][3].item<float>(), 8.0f);
}

}  // namespace
}  // namespace g2dp
