// Progress lines (see progress.h).
#include "experiments/sweep/progress.h"

#include <unistd.h>

#include <iomanip>
#include <iostream>
#include <sstream>

namespace g2dp {

Progress::Progress(std::string what, size_t total, int interactive)
    : what_(std::move(what)),
      total_(total),
      live_(interactive < 0 ? isatty(STDERR_FILENO) != 0 : interactive != 0),
      start_(std::chrono::steady_clock::now()) {}

std::string Progress::Clock(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  std::ostringstream out;
  out << s / 60 << "m" << std::setw(2) << std::setfill('0') << s % 60 << "s";
  return out.str();
}

void Progress::Done() {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double eta = done_ > 0 ? elapsed / done_ * (total_ - done_) : 0.0;
  if (live_) {
    std::cerr << "\r" << what_ << " [" << done_ << "/" << total_ << "] " << Clock(elapsed)
              << " elapsed, ETA " << Clock(eta) << "   " << std::flush;
    return;
  }
  while (next_decile_ <= 10 && done_ * 10 >= next_decile_ * total_) {
    std::cerr << what_ << ": " << 10 * next_decile_ << " % (" << done_ << "/" << total_ << "), "
              << Clock(elapsed) << " elapsed, ETA " << Clock(eta) << "\n";
    ++next_decile_;
  }
}

void Progress::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (live_ && done_ > 0) std::cerr << "\n";
}

}  // namespace g2dp
