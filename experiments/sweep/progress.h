// Progress of a long run on stderr: on a terminal one line rewritten in place with the count,
// elapsed time and ETA (the elapsed time scaled by the weight left over the weight done: items
// weigh 1, or what the caller gives, e.g. each job's expected wall time); otherwise (a log file, a
// Slurm job) one line per finished 10 %, so logs do not fill with carriage returns, and one more
// whenever 5 minutes passed without a line (a tenth of a 20-hour run is two hours).
//
//   Progress progress("experiment guidance_modality", jobs.size());
//   ... progress.Done();  // from any thread, once per finished item
//   progress.Finish();
#pragma once

#include <chrono>
#include <iosfwd>
#include <mutex>
#include <string>

namespace g2dp {

class Progress {
 public:
  // `interactive`: -1 decides by isatty(stderr), 0 forces log lines, 1 forces the live line.
  // `out`: where the lines go (nullptr: std::cerr).
  Progress(std::string what, size_t total, int interactive = -1, std::ostream* out = nullptr);
  // Log mode: the longest time between two lines (default 300 s; 0: a line per item).
  void set_log_interval(double seconds) { log_interval_s_ = seconds; }
  // The ETA's weights: Done(w) after an item that weighs w, out of `total` for all items.
  void set_total_weight(double total) { total_weight_ = total; }
  void Done(double weight = 1.0);
  void Finish();

  // "3m07s".
  static std::string Clock(double seconds);
  // The time left when `done` of `total` weight took `elapsed_s`: elapsed_s (total - done) / done
  // (0 before anything is done).
  static double Eta(double elapsed_s, double done, double total);

 private:
  std::string what_;
  size_t total_;
  size_t done_ = 0;
  double total_weight_;
  double done_weight_ = 0.0;
  int next_decile_ = 1;
  bool live_;
  std::ostream* out_;
  double log_interval_s_ = 300.0;
  std::chrono::steady_clock::time_point start_;
  double last_line_s_ = 0.0;  // elapsed seconds at the last log line
  std::mutex mutex_;
};

}  // namespace g2dp
