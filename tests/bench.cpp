// The benchmark program of `make bench`. Figures are measured in one run, so ratios between
// them (for example training GFLOP/s against the machine's own sgemm) are meaningful even on
// a shared, noisy machine.
#include "bench.hpp"

int main() {
  micarl::bench::environments();
  micarl::bench::micarl();
  micarl::bench::baselines();
  return 0;
}
