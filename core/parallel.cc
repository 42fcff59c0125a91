// Parallel loop over indices (see parallel.h).
#include "core/parallel.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

namespace g2dp {

void ParallelFor(int n, int threads, const std::function<void(int)>& job,
                 const std::function<void(int, int)>& progress) {
  std::atomic<int> next{0}, done{0};
  auto worker = [&] {
    for (int i = next++; i < n; i = next++) {
      job(i);
      ++done;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, threads); ++t) pool.emplace_back(worker);
  auto last = std::chrono::steady_clock::now();
  while (progress && done.load() < n) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    if (std::chrono::steady_clock::now() - last > std::chrono::seconds(1)) {
      last = std::chrono::steady_clock::now();
      progress(done.load(), n);
    }
  }
  for (std::thread& t : pool) t.join();
  if (progress) progress(n, n);
}

}  // namespace g2dp
