// DQN's replay memory: the last `capacity` one-step transitions (s, a, r, s', done) in a ring,
// sampled uniformly with replacement into preallocated minibatch matrices.
// (Named transition_buffer rather than replay_* : src/cli/replay* is the environment replay tool.)
#pragma once
#include <Eigen/Core>

#include "common/rng.hpp"

namespace micarl {

class TransitionBuffer {
 public:
  TransitionBuffer(int observation_size, int capacity)
      : states_(observation_size, capacity), next_states_(observation_size, capacity),
        actions_(capacity), rewards_(capacity), dones_(capacity) {}

  int capacity() const { return static_cast<int>(actions_.size()); }
  int size() const { return size_; }

  // Stores a transition, overwriting the oldest one when full. `done`: no bootstrap from s'.
  void add(const float* state, int action, double reward, const float* next_state, bool done) {
    const int n = static_cast<int>(states_.rows());
    for (int k = 0; k < n; ++k) {
      states_(k, next_) = state[k];
      next_states_(k, next_) = next_state[k];
    }
    actions_[next_] = action;
    rewards_[next_] = static_cast<float>(reward);
    dones_[next_] = done ? 1.0f : 0.0f;
    next_ = (next_ + 1) % capacity();
    if (size_ < capacity()) ++size_;
  }

  // The whole memory (a checkpoint saves and restores it): the ring's arrays, next slot, size.
  struct Contents {
    Eigen::MatrixXf* states;
    Eigen::MatrixXf* next_states;
    Eigen::VectorXi* actions;
    Eigen::VectorXf* rewards;
    Eigen::VectorXf* dones;
    int* next;
    int* size;
  };
  Contents contents() { return {&states_, &next_states_, &actions_, &rewards_, &dones_, &next_, &size_}; }

  // The most recent transition's fields (for tests).
  int last_index() const { return (next_ + capacity() - 1) % capacity(); }
  float done(int i) const { return dones_[i]; }
  float reward(int i) const { return rewards_[i]; }
  int action(int i) const { return actions_[i]; }
  Eigen::Block<const Eigen::MatrixXf, Eigen::Dynamic, 1, true> state(int i) const { return states_.col(i); }
  Eigen::Block<const Eigen::MatrixXf, Eigen::Dynamic, 1, true> next_state(int i) const { return next_states_.col(i); }

  struct Batch {
    Eigen::MatrixXf states, next_states;  // observation_size x batch
    Eigen::VectorXi actions;
    Eigen::VectorXf rewards, dones;
  };

  // Draws batch.actions.size() indices uniformly with replacement from the stored transitions.
  void sample(Rng& rng, Batch& batch) const {
    const int m = static_cast<int>(batch.actions.size());
    for (int j = 0; j < m; ++j) {
      const int i = rng.uniform_int(size_);
      batch.states.col(j) = states_.col(i);
      batch.next_states.col(j) = next_states_.col(i);
      batch.actions[j] = actions_[i];
      batch.rewards[j] = rewards_[i];
      batch.dones[j] = dones_[i];
    }
  }

  Batch make_batch(int batch_size) const {
    Batch b;
    b.states.resize(states_.rows(), batch_size);
    b.next_states.resize(states_.rows(), batch_size);
    b.actions.resize(batch_size);
    b.rewards.resize(batch_size);
    b.dones.resize(batch_size);
    return b;
  }

 private:
  Eigen::MatrixXf states_, next_states_;
  Eigen::VectorXi actions_;
  Eigen::VectorXf rewards_, dones_;
  int next_ = 0, size_ = 0;
};

}  // namespace micarl
