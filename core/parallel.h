// A minimal parallel loop over indices on std::thread workers, used where scenarios are processed
// independently (suite generation, statistics). Work is handed out one index at a time from an
// atomic counter, so the result of job(i) never depends on the thread count as long as job(i)
// depends on i alone.
#pragma once

#include <functional>

namespace g2dp {

// Runs job(i) for every i in [0, n) on max(1, threads) workers (the calling thread only waits and
// reports). `progress(done, n)`, when set, is called from the calling thread about once a second
// and once at the end. Jobs must not throw (an escaping exception terminates the program): catch
// and record inside the job.
void ParallelFor(int n, int threads, const std::function<void(int)>& job,
                 const std::function<void(int done, int total)>& progress = {});

}  // namespace g2dp
