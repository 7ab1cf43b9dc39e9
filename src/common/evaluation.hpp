// The `eval_reward` column: the current policy on fresh episodes of a separate environment copy
// (FACTS §3). The episodes run side by side, so that the policy acts on all their states with one
// batched call.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "environment.hpp"

namespace micarl {

// `act(observations, actions)`: observations is observation_size x m (one column per running
// episode); the policy writes m actions. Returns the mean undiscounted return of `episodes`
// episodes (NaN for 0 episodes). Resets draw from `rng`.
template <class BatchPolicy>
double evaluate_policy(const std::string& env_id, int episodes, Rng& rng, BatchPolicy&& act) {
  if (episodes <= 0) return std::numeric_limits<double>::quiet_NaN();
  std::vector<std::unique_ptr<Environment>> envs;
  for (int k = 0; k < episodes; ++k) {
    envs.push_back(make_environment(env_id));
    envs.back()->reset(rng);
  }
  const int obs_size = envs.front()->observation_size();
  std::vector<int> running(episodes), actions(episodes);
  for (int k = 0; k < episodes; ++k) running[k] = k;
  Eigen::MatrixXf observations(obs_size, episodes);
  double total = 0;
  while (!running.empty()) {
    const int m = static_cast<int>(running.size());
    for (int j = 0; j < m; ++j) envs[running[j]]->observe(observations.col(j).data());
    act(observations.leftCols(m), actions.data());
    int kept = 0;
    for (int j = 0; j < m; ++j) {
      const Step s = envs[running[j]]->step(actions[j]);
      total += s.reward;
      if (!s.done()) running[kept++] = running[j];
    }
    running.resize(kept);
  }
  return total / episodes;
}

}  // namespace micarl
