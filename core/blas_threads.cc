// BLAS thread control (see blas_threads.h).
#include "core/blas_threads.h"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>

namespace g2dp {
namespace {

using SetThreadsFn = void (*)(int);

SetThreadsFn FindOpenBlasSetter() {
  return reinterpret_cast<SetThreadsFn>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
}

}  // namespace

bool SetBlasThreads(int n) {
  const SetThreadsFn set = FindOpenBlasSetter();
  if (set == nullptr) return false;
  set(std::max(1, n));
  return true;
}

int ApplyDefaultBlasThreads() {
  if (std::getenv("OPENBLAS_NUM_THREADS") != nullptr) return 0;
  return SetBlasThreads(1) ? 1 : 0;
}

}  // namespace g2dp
