// Environment speed: single-thread steps per second with uniform random actions from the
// package Rng, observing after every step and resetting when an episode ends, stepped through
// Environment& as the trainers do (each call is a virtual call; stepping the concrete `final`
// types instead measured the same within noise).
#include <algorithm>
#include <memory>
#include <string>

#include "bench.hpp"
#include "environment.hpp"

namespace micarl::bench {
namespace {

// Runs `steps` steps; returns a checksum of the observations so the work cannot be elided.
double run(Environment& env, Rng& rng, long steps) {
  float observation[16];
  double checksum = 0;
  const int actions = env.action_count();
  env.reset(rng);
  for (long i = 0; i < steps; ++i) {
    const Step step = env.step(rng.uniform_int(actions));
    env.observe(observation);
    checksum += observation[0];
    if (step.done()) env.reset(rng);
  }
  return checksum;
}

}  // namespace

void environments() {
  for (const std::string& id : environment_ids()) {
    std::unique_ptr<Environment> env = make_environment(id);
    Rng rng(12345);
    volatile double sink = 0;
    // Calibrate: grow the step count until one run lasts at least 0.05 s.
    long steps = 100000;
    for (;;) {
      const auto start = thread_cpu_clock::now();
      sink = sink + run(*env, rng, steps);
      const double elapsed = seconds_since(start);
      if (elapsed >= 0.05) {
        steps = static_cast<long>(steps * (0.5 / 3) / elapsed);
        break;
      }
      steps *= 4;
    }
    // Three runs of ~0.17 s; the best one is reported (a shared machine only ever slows a run).
    double best = 0;
    for (int repeat = 0; repeat < 3; ++repeat) {
      const auto start = thread_cpu_clock::now();
      sink = sink + run(*env, rng, steps);
      best = std::max(best, steps / seconds_since(start));
    }
    report(("steps_per_second_" + id).c_str(), best, "steps/s");
  }
}

}  // namespace micarl::bench
