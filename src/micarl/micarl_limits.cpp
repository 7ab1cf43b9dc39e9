#include "micarl/micarl_limits.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "environment.hpp"
#include "common/input_checks.hpp"

namespace micarl {

double micarl_logit_bound(const MicaRLSettings& s, double max_abs_reward) {
  const double steps = static_cast<double>(s.iterations) * s.samples;
  const double horizon = s.gamma < 1 ? std::min(1 / (1 - s.gamma), steps) : steps;
  return s.eta * s.iterations * max_abs_reward * horizon;
}

double micarl_memory_bytes(const MicaRLSettings& s, int input_size, int actions) {
  const double n = s.block_size, blocks = s.iterations, a = actions;
  const double features = input_size + blocks * n;
  const double rows = std::ceil(features / 16) * 16;
  const double columns = static_cast<double>(s.samples) + s.envs + std::max(64, s.samples / 8);
  const double store = rows * columns;
  double frozen = n * (blocks * input_size + n * blocks * (blocks - 1) / 2);  // block k reads input + k n
  const double heads = 2 * a * features;
  double trainable = 4 * (rows * (n + a) + n + a * n + a);  // parameters, gradient, Adam's m and v
  double gathered = 0;
  if (s.fan_in != CascadeQNetwork::kAllUnits) {
    // --fan-in m: block k reads input + min(m, k n) features; the last block's weights too.
    frozen = 0;
    for (int k = 0; k < s.iterations; ++k) frozen += n * (input_size + std::min<double>(s.fan_in, k * n));
    const double reads = input_size + std::min<double>(s.fan_in, (blocks - 1) * n);
    trainable = 4 * (reads * n + rows * a + n + a * n + a);
    gathered = reads * columns;  // the block's input rows of every state, gathered (FeatureStore::gather_rows)
  }
  const double per_state = 3 * a * columns + columns * n;         // sum head, Q, delta; the new block's inputs
  // --precision bf16: the store's bf16 copy (rows padded to 32) and F's (a fan-in: W_do's), at 2 bytes a value.
  const double rounded = s.fan_in == CascadeQNetwork::kAllUnits ? n + a : a;
  const double bf16_copies = s.bf16 ? 2 * (std::ceil(features / 32) * 32 * (columns + rounded)) : 0;
  return 4 * (store + frozen + heads + trainable + per_state + gathered) + bf16_copies;  // floats, then bf16
}

double micarl_run_seconds(const MicaRLSettings& s, int input_size, int actions) {
  constexpr double kSecondsPerMultiplyAdd = 4.418e-11, kSecondsPerTransition = 9.44e-6;
  const double n = s.block_size, epochs = s.epochs;
  const double acting_penalty = s.envs >= 16 ? 1 : 1 + 2 * (16.0 - s.envs) / 15;  // 3 with one copy
  double per_state = 0;  // multiply-adds per collected transition, over the whole run
  // --fan-in: the heads' passes over the whole feature store in every epoch, memory traffic that
  // the multiply-adds do not count (a state's features read per epoch, over the whole run). Its
  // cost per feature read is fit to the stored fan-in runs (results/runs/micarl-*-fan*, the
  // fastest seed of each of the first seven configurations, made on a Zen 3 core without AVX-512,
  // two at a time, sharing the memory bandwidth): 1.8e-9 to 2.9e-9 s, 2.3e-9 their middle. (Those
  // made later on the Zen 5 with an ARCH=znver3 build ran a memory-bound iteration up to three
  // times faster: tests/test_run_cost.cpp.) In the full cascade the same reads come with the
  // block's n multiply-adds per feature and are inside its constant.
  constexpr double kSecondsPerFeatureStreamed = 2.3e-9;
  double streamed = 0;
  if (s.fan_in == CascadeQNetwork::kAllUnits) {
    for (int i = 1; i <= s.iterations; ++i)
      per_state += epochs * (input_size + n * (i - 1)) * n + acting_penalty * n * n * i * static_cast<double>(i) / 2;
  } else {
    // --fan-in m: the block reads input + min(m, n (i-1)) features, the delta head all of them;
    // acting, each block its own inputs and the sum head every feature.
    double acting = 0;  // multiply-adds of one state through the frozen blocks of iteration i
    for (int i = 1; i <= s.iterations; ++i) {
      const double features = input_size + n * (i - 1), reads = input_size + std::min<double>(s.fan_in, n * (i - 1));
      acting += reads * n;
      per_state += epochs * (reads * n + features * actions) + acting_penalty * (acting + features * actions);
      streamed += epochs * features;
    }
  }
  const double transitions = static_cast<double>(s.iterations) * s.samples;
  return s.samples * (per_state * kSecondsPerMultiplyAdd + streamed * kSecondsPerFeatureStreamed) + transitions * kSecondsPerTransition;
}

double micarl_evaluation_bytes(const MicaRLSettings& s, int input_size, int actions, int episodes) {
  const double features = input_size + static_cast<double>(s.iterations) * s.block_size;
  constexpr double kEnvironmentCopyBytes = 1024;  // an environment, its random stream and bookkeeping
  return episodes * (kEnvironmentCopyBytes + 4.0 * (input_size + features + 3.0 * actions) + 8.0 * input_size);
}

void check_micarl_limits(const MicaRLSettings& s, const std::string& env_id, int evaluation_episodes) {
  const auto env = make_environment(env_id);
  char message[512];
  const double logit = micarl_logit_bound(s, env->max_abs_reward());
  if (!(logit <= kLargestLogit)) {
    std::snprintf(message, sizeof message,
                  "--eta %g is too large for float: eta * iterations * max|r| / (1 - gamma) = %g * %d * %g * %g = %g "
                  "exceeds %g (logits must stay far below float's 3.4e38)",
                  s.eta, s.eta, s.iterations, env->max_abs_reward(), logit / (s.eta * s.iterations * env->max_abs_reward()),
                  logit, kLargestLogit);
    throw ConfigError(message);
  }
  const double needed = micarl_memory_bytes(s, env->observation_size(), env->action_count()) +
                        micarl_evaluation_bytes(s, env->observation_size(), env->action_count(), evaluation_episodes);
  const double available = machine_memory_bytes();
  if (available > 0 && needed > available) {
    std::snprintf(message, sizeof message,
                  "this run needs about %.3g GB of memory at its last iteration (--n %d, --iterations %d, --samples %d, "
                  "--envs %d, with its evaluation episodes), more than the %.3g GB this machine has (MemTotal in /proc/meminfo)",
                  needed / 1e9, s.block_size, s.iterations, s.samples, s.envs, available / 1e9);
    throw ConfigError(message);
  }
  if (s.iterations > kMostRows)
    throw ConfigError("--iterations " + std::to_string(s.iterations) + ": at most " + std::to_string(kMostRows) +
                      " rows a run (each row rewrites and syncs a checkpoint holding every row so far)");
  const double seconds = micarl_run_seconds(s, env->observation_size());
  if (!(seconds <= kLongestRunSeconds)) {
    std::snprintf(message, sizeof message,
                  "this run would take about %.3g years on one core (--n %d, --iterations %d, --samples %d, --epochs %d): "
                  "at most a year is accepted",
                  seconds / kLongestRunSeconds, s.block_size, s.iterations, s.samples, s.epochs);
    throw ConfigError(message);
  }
}

}  // namespace micarl
