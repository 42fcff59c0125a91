// Progress of a long run on stderr: on a terminal one line rewritten in place with the count,
// elapsed time and ETA; otherwise (a log file, a Slurm job) one line per finished 10 %, so logs do
// not fill with carriage returns.
//
//   Progress progress("experiment guidance_modality", jobs.size());
//   ... progress.Done();  // from any thread, once per finished item
//   progress.Finish();
#pragma once

#include <chrono>
#include <mutex>
#include <string>

namespace g2dp {

class Progress {
 public:
  // `interactive`: -1 decides by isatty(stderr), 0 forces log lines, 1 forces the live line.
  Progress(std::string what, size_t total, int interactive = -1);
  void Done();
  void Finish();

  // "3m07s".
  static std::string Clock(double seconds);

 private:
  std::string what_;
  size_t total_;
  size_t done_ = 0;
  int next_decile_ = 1;
  bool live_;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
};

}  // namespace g2dp
