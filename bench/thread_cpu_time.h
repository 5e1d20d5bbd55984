// CPU time of the calling thread spent in fn(), in seconds: for side-by-side benchmarks run on
// one thread, so a shared machine's waiting is counted for neither side.
#pragma once
#include <ctime>

namespace edgebench::bench {

template <typename Fn>
double thread_cpu_seconds(Fn&& fn) {
  timespec t0{}, t1{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t0);
  fn();
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t1);
  return double(t1.tv_sec - t0.tv_sec) + 1e-9 * double(t1.tv_nsec - t0.tv_nsec);
}

}  // namespace edgebench::bench
