// K copies of one environment stepped together, so that action selection for all of them is
// one batched matrix product. Each copy has its own random stream for its resets.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "environment.hpp"

namespace micarl {

class EnvironmentBatch {
 public:
  // K copies of `id`, each given rng.split() and reset once.
  EnvironmentBatch(const std::string& id, int copies, Rng& rng);

  int size() const { return static_cast<int>(copies_.size()); }
  int observation_size() const { return copies_.front()->observation_size(); }
  int action_count() const { return copies_.front()->action_count(); }
  Environment& copy(int k) { return *copies_[k]; }
  const Environment& copy(int k) const { return *copies_[k]; }
  Rng& rng(int k) { return rngs_[k]; }  // copy k's reset stream
  const Rng& rng(int k) const { return rngs_[k]; }

  // Starts a new episode in copy k, from that copy's own stream.
  void reset(int k) { copies_[k]->reset(rngs_[k]); }

  // Column k of `observations` (observation_size() x size()) becomes copy k's observation.
  void observe(Eigen::Ref<Eigen::MatrixXf> observations) const;
  void observe(int k, float* observation) const { copies_[k]->observe(observation); }

  // Steps every copy k with actions[k]; results[k] receives its outcome. No automatic reset.
  void step(const int* actions, Step* results);

 private:
  std::vector<std::unique_ptr<Environment>> copies_;
  std::vector<Rng> rngs_;
};

}  // namespace micarl
