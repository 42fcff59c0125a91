// Progress lines (see progress.h).
#include "experiments/sweep/progress.h"

#include <unistd.h>

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace g2dp {

Progress::Progress(std::string what, size_t total, int interactive, std::ostream* out)
    : what_(std::move(what)),
      total_(total),
      total_weight_(static_cast<double>(total)),
      live_(interactive < 0 ? isatty(STDERR_FILENO) != 0 : interactive != 0),
      out_(out ? out : &std::cerr),
      start_(std::chrono::steady_clock::now()) {}

std::string Progress::Clock(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  std::ostringstream out;
  out << s / 60 << "m" << std::setw(2) << std::setfill('0') << s % 60 << "s";
  return out.str();
}

double Progress::Eta(double elapsed_s, double done, double total) {
  return done > 0.0 ? elapsed_s * std::max(0.0, total - done) / done : 0.0;
}

void Progress::Done(double weight) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  done_weight_ += weight;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double eta = Eta(elapsed, done_weight_, total_weight_);
  if (live_) {
    *out_ << "\r" << what_ << " [" << done_ << "/" << total_ << "] " << Clock(elapsed)
          << " elapsed, ETA " << Clock(eta) << "   " << std::flush;
    return;
  }
  bool line = false;
  while (next_decile_ <= 10 && done_ * 10 >= next_decile_ * total_) {
    ++next_decile_;
    line = true;
  }
  if (!line && elapsed - last_line_s_ < log_interval_s_) return;
  last_line_s_ = elapsed;
  *out_ << what_ << ": " << 100 * done_ / std::max<size_t>(total_, 1) << " % (" << done_ << "/"
        << total_ << "), " << Clock(elapsed) << " elapsed, ETA " << Clock(eta) << std::endl;
}

void Progress::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (live_ && done_ > 0) *out_ << "\n";
}

}  // namespace g2dp
