#include "edgebench/batch/progress.h"

#include <unistd.h>

#include <cstdio>

namespace edgebench {

Progress::Progress(const char* label, const char* unit, size_t total, size_t already_done, bool quiet)
    : label_(label), unit_(unit), total_(total), start_done_(already_done), quiet_(quiet), tty_(isatty(STDERR_FILENO) == 1),
      start_(Clock::now()), last_(start_) {}

void Progress::update(size_t done, size_t failures) {
  if (quiet_) return;
  const auto now = Clock::now();
  if (now - last_ < (tty_ ? std::chrono::milliseconds(200) : std::chrono::milliseconds(10000))) return;
  last_ = now;
  print(done, failures, false);
}

void Progress::finish(size_t done, size_t failures) {
  if (!quiet_) print(done, failures, true);
}

void Progress::print(size_t done, size_t failures, bool final) {
  const double seconds = std::chrono::duration<double>(Clock::now() - start_).count();
  const double rate = seconds > 0 ? double(done - start_done_) / seconds : 0;
  const double eta = rate > 0 ? double(total_ - done) / rate : 0;
  const double percent = total_ ? 100.0 * double(done) / double(total_) : 100.0;
  std::fprintf(stderr, "%s%s: %zu/%zu inputs (%.0f%%), %.1f %s/s, ETA %.0f s, %zu failures%s", tty_ ? "\r" : "", label_,
               done, total_, percent, rate, unit_, eta, failures, tty_ && !final ? "   " : "\n");
  std::fflush(stderr);
}

}  // namespace edgebench
