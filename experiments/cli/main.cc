// g2dp: grid-guided diffusion motion planning toolkit. `g2dp --help` lists the subcommands.
#include <malloc.h>

#include <cstdlib>
#include <exception>
#include <iostream>

#include "core/blas_threads.h"
#include "experiments/cli/commands.h"

namespace {

// LibTorch frees and re-allocates its activation buffers at every training step and planning
// call. Above glibc's default mmap threshold each one is a fresh mapping whose pages the kernel
// faults in and zero-fills: 17 % of a training step's time (perf). Serving blocks up to 64 MiB
// from the heap, and keeping freed memory there, removes that. MALLOC_MMAP_THRESHOLD_ in the
// environment leaves glibc's setting alone.
void KeepTensorBuffersOnTheHeap() {
  if (std::getenv("MALLOC_MMAP_THRESHOLD_") != nullptr) return;
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
}

}  // namespace

int main(int argc, char** argv) {
  KeepTensorBuffersOnTheHeap();
  g2dp::ApplyDefaultBlasThreads();  // one OpenBLAS thread unless OPENBLAS_NUM_THREADS is set
  CLI::App app{"g2dp: guided diffusion motion planning toolkit (github.com/g2dp)"};
  app.require_subcommand(1);
  for (g2dp::CommandAdder add : g2dp::BuiltinCommands()) add(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "g2dp: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
