// Speed of the baselines with the authors' settings, single thread, evaluation included:
// environment steps per second of the training loop (DQN after learning has started, so with
// its one gradient step of 200 transitions per environment step; A2C with its update every 200).
#include <Eigen/Core>

#include "baselines/a2c.hpp"
#include "bench.hpp"
#include "baselines/dqn.hpp"

namespace micarl::bench {

namespace {

// `steps` steps of the training loop as `micarl train` runs it: each step, and every 1 000 steps
// an evaluation on 10 fresh episodes.
template <class Agent>
double steps_per_second(Agent& agent, const std::string& env_id, long steps) {
  const auto start = thread_cpu_clock::now();
  for (long t = 1; t <= steps; ++t) {
    agent.step();
    if (t % 1000 == 0)
      evaluate_policy(env_id, 10, agent.evaluation_rng(), [&](const Eigen::Ref<const Eigen::MatrixXf>& obs, int* actions) {
        agent.act_for_evaluation(obs, actions);
      });
  }
  return steps / seconds_since(start);
}

}  // namespace

void baselines() {
  Eigen::setNbThreads(1);
  for (const std::string& id : environment_ids()) {
    {
      Dqn dqn(id, DqnSettings{}, 1);
      for (long t = 0; t < DqnSettings{}.learning_starts; ++t) dqn.step();  // untimed: random actions, no updates
      const long timed = id == "CartPole-v1" ? 20'000 : 10'000;
      report(("dqn_steps_per_second_" + id).c_str(), steps_per_second(dqn, id, timed), "steps/s");
    }
    {
      A2c a2c(id, A2cSettings{}, 1);
      const long timed = id == "CartPole-v1" ? 400'000 : 200'000;
      report(("a2c_steps_per_second_" + id).c_str(), steps_per_second(a2c, id, timed), "steps/s");
    }
  }
}

}  // namespace micarl::bench
