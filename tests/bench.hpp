// `make bench`: single-thread speed figures, one line each: "bench: NAME VALUE UNIT".
// Each part of the package has its own bench file; tests/bench.cpp runs them in order.
#pragma once
#include <chrono>
#include <cstdio>
#include <ctime>
#include <string>

namespace micarl::bench {

inline void report(const char* name, double value, const char* unit) {
  std::printf("bench: %s %.6g %s\n", name, value, unit);
  std::fflush(stdout);
}

// Every figure is timed in the CPU time of the benchmark's own thread: the work is single-threaded,
// so this is its time on one core, and the time slices that other processes take on a shared
// machine do not count (their cache and memory traffic still can).
struct thread_cpu_clock {
  using duration = std::chrono::nanoseconds;
  using rep = duration::rep;
  using period = duration::period;
  using time_point = std::chrono::time_point<thread_cpu_clock>;
  static constexpr bool is_steady = true;
  static time_point now() {
    timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return time_point(duration(static_cast<rep>(t.tv_sec) * 1'000'000'000 + t.tv_nsec));
  }
};

inline double seconds_since(thread_cpu_clock::time_point start) {
  return std::chrono::duration<double>(thread_cpu_clock::now() - start).count();
}

void kernels();       // tests/bench_kernels.cpp: the FMA peaks and MicaRL's products
double fma_peak_fp32();  // GFLOP/s measured by kernels() (0 without AVX-512)
void environments();  // tests/bench_environments.cpp
void micarl();        // tests/bench_micarl.cpp
void baselines();     // tests/bench_baselines.cpp
void cost();          // tests/bench_micarl.cpp: seconds per iteration, full cascade and --fan-in

}  // namespace micarl::bench
