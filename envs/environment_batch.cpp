#include "environment_batch.hpp"

namespace micarl {

EnvironmentBatch::EnvironmentBatch(const std::string& id, int copies, Rng& rng) {
  if (copies < 1) throw std::invalid_argument("an environment batch needs at least one copy");
  for (int k = 0; k < copies; ++k) {
    copies_.push_back(make_environment(id));
    rngs_.push_back(rng.split());
    copies_.back()->reset(rngs_.back());
  }
}

void EnvironmentBatch::observe(Eigen::Ref<Eigen::MatrixXf> observations) const {
  for (int k = 0; k < size(); ++k) copies_[k]->observe(observations.col(k).data());
}

void EnvironmentBatch::step(const int* actions, Step* results) {
  for (int k = 0; k < size(); ++k) results[k] = copies_[k]->step(actions[k]);
}

}  // namespace micarl
