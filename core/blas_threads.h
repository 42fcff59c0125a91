// Threads of the BLAS library that LibTorch calls for matrix products.
//
// Debian's LibTorch runs its GEMMs on OpenBLAS (libopenblas0-pthread), whose own thread pool
// defaults to one thread per core and busy-waits between calls. Inside a planner that already
// runs one scenario per core this oversubscribes the machine (the planning-call times with and
// without it: docs/diffusion.md, "One BLAS thread per planner"). g2dp therefore sets the pool
// explicitly: one thread in closed loop, the configured thread count in training.
#pragma once

namespace g2dp {

// Sets OpenBLAS's thread count when OpenBLAS is loaded (found at run time, no link
// dependency); returns false when no OpenBLAS is present. n < 1 is treated as 1.
bool SetBlasThreads(int n);

// The g2dp executable's default: one BLAS thread, unless the user set OPENBLAS_NUM_THREADS
// (then the environment wins and nothing changes). Returns the thread count in effect, or 0
// when no OpenBLAS is loaded or the environment decides.
int ApplyDefaultBlasThreads();

}  // namespace g2dp
