// What a MicaRL run must fit in, checked before it starts: float range for its logits
// and the machine's memory for its largest iteration; and how long it takes.
#pragma once
#include <string>

#include "micarl/micarl.hpp"

namespace micarl {

// The largest logit the policy may compute: pi ∝ exp(eta * sum_{k<i} Q_k) with at most
// `iterations` Q-functions, each bounded by |Q| <= max|r| * H where H = 1/(1-gamma) (or, for
// gamma = 1, the run's whole number of steps). eta * iterations * max|r| * H must stay below this
// bound, eight orders of magnitude under FLT_MAX (3.4e38), so that the float logits, their sums
// over actions and KL terms of log-probabilities that large stay finite.
constexpr double kLargestLogit = 1e30;
double micarl_logit_bound(const MicaRLSettings& s, double max_abs_reward);

// Bytes a run needs at its last iteration: the feature store (input + iterations * n rounded up
// to 16 rows, samples + envs + max(64, samples / 8) columns), the frozen blocks, the heads, the
// trainable block with its gradient and Adam moments, and the per-state head values.
double micarl_memory_bytes(const MicaRLSettings& s, int input_size, int actions);

// Seconds a run takes alone on one core of the machine of REPRODUCE.md (AVX-512 kernels): the
// multiply-adds of training (iteration i: samples * E epochs through a block of n units reading
// input + n (i - 1) features) and of acting (about n^2 i^2 / 2 per state through the frozen blocks,
// three times dearer per state with one environment copy than with 16), plus a cost per
// transition. Its two constants fit the measured CartPole n = 10 (31 s) and Acrobot n = 50 (547 s).
// With --fan-in the same constants over the products a fan-in block makes (and the heads'
// products over every feature, which then no longer vanish beside the blocks'), plus the heads'
// memory traffic over the feature store, fit to the stored fan-in runs: `actions` counts there only.
double micarl_run_seconds(const MicaRLSettings& s, int input_size, int actions = 3);

// Bytes the evaluation episodes of one row hold at once (they run side by side): per episode an
// environment copy, its observation and, through the cascade, its features, logits and actions.
double micarl_evaluation_bytes(const MicaRLSettings& s, int input_size, int actions, int episodes);

// The longest run accepted: a year on one core of the machine of REPRODUCE.md (the paper's longest
// run takes 15 minutes; --epochs 2000000000 or --iterations 100000 would never end, the run's
// checkpoint and lock held all along). And the most rows: 10 000 (the paper's runs have 100;
// each row rewrites and syncs a checkpoint that holds every row so far).
constexpr double kLongestRunSeconds = 365.0 * 86400;
constexpr long kMostRows = 10000;

// ConfigError when the logit bound, the memory of the run and its evaluation episodes (vs
// MemTotal), the rows or the wall time (above) are exceeded. `--estimate-seconds` checks the same.
void check_micarl_limits(const MicaRLSettings& s, const std::string& env_id, int evaluation_episodes = 0);

}  // namespace micarl
