// The benchmark program of `make bench`. Figures are measured in one run, so ratios between
// them (for example training GFLOP/s against the machine's own FMA peak) are meaningful even on
// a shared, noisy machine. `build/bench PART...` runs only those parts (kernels, environments,
// micarl, baselines, cost); the FP32 peak is always measured first.
#include <cstring>

#include "bench.hpp"

int main(int argc, char** argv) {
  const auto wanted = [&](const char* part) {
    if (argc < 2) return true;
    for (int i = 1; i < argc; ++i)
      if (std::strcmp(argv[i], part) == 0) return true;
    return false;
  };
  micarl::bench::kernels();
  if (wanted("environments")) micarl::bench::environments();
  if (wanted("micarl")) micarl::bench::micarl();
  if (wanted("baselines")) micarl::bench::baselines();
  if (wanted("cost")) micarl::bench::cost();
  return 0;
}
