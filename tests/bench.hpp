// `make bench`: single-thread speed figures, one line each: "bench: NAME VALUE UNIT".
// Each part of the package has its own bench file; tests/bench.cpp runs them in order.
#pragma once
#include <chrono>
#include <cstdio>

namespace micarl::bench {

inline void report(const char* name, double value, const char* unit) {
  std::printf("bench: %s %.6g %s\n", name, value, unit);
  std::fflush(stdout);
}

inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void environments();  // tests/bench_environments.cpp
void micarl();        // tests/bench_micarl.cpp
void baselines();     // tests/bench_baselines.cpp

}  // namespace micarl::bench
