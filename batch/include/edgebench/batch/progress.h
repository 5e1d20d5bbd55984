// Progress of a long run on stderr: a live line on a terminal, a plain line every 10 s otherwise.
#pragma once
#include <chrono>
#include <cstddef>

namespace edgebench {

class Progress {
 public:
  // `label` starts each line ("prep", "render"); `unit` names what is counted per second.
  Progress(const char* label, const char* unit, size_t total, size_t already_done, bool quiet);
  void update(size_t done, size_t failures);  // cheap when nothing is due
  void finish(size_t done, size_t failures);

 private:
  void print(size_t done, size_t failures, bool final);
  using Clock = std::chrono::steady_clock;
  const char *label_, *unit_;
  size_t total_, start_done_;
  bool quiet_, tty_;
  Clock::time_point start_, last_;
};

}  // namespace edgebench
