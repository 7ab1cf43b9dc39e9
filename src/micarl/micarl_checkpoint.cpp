// MicaRL's state between two iterations, for checkpoints (src/io/checkpoint.hpp). What an
// iteration recomputes from scratch (the feature store, transitions, the trainable block and its
// Adam state: fresh every epoch) is not saved.
#include "io/checkpoint.hpp"
#include "micarl/micarl.hpp"

namespace micarl {

void MicaRL::save(CheckpointWriter& out) const {
  out.put_value<std::int64_t>(iteration_);
  out.put_value<std::int64_t>(steps_);
  for (const Rng* rng : {&rng_, &action_rng_, &init_rng_, &shuffle_rng_}) out.put_rng(*rng);
  for (int k = 0; k < envs_.size(); ++k) {
    out.put_environment(envs_.copy(k));
    out.put_rng(envs_.rng(k));
  }
  out.put_vector(returns_.running());
  out.put_vector(returns_.window());
  out.put_value<std::int64_t>(returns_.episodes());
  // The cascade: every frozen block, then both heads.
  out.put_value<std::int64_t>(network_.blocks());
  for (int k = 0; k < network_.blocks(); ++k) {
    out.put_matrix(network_.block_weights_t(k));
    out.put_matrix(network_.block_bias(k));
  }
  out.put_matrix(network_.q_weights());
  out.put_matrix(network_.q_bias());
  out.put_matrix(network_.sum_weights());
  out.put_matrix(network_.sum_bias());
  // Collection: the action already drawn in each copy, and which episodes have just ended.
  out.put_vector(pending_);
  out.put_vector(ended_);
  out.put_value(has_pending_);
}

void MicaRL::load(CheckpointReader& in) {
  if (iteration_ != 0 || network_.blocks() != 0) in.fail("loaded into an agent that has already trained");
  iteration_ = static_cast<int>(in.get_value<std::int64_t>());
  steps_ = static_cast<long>(in.get_value<std::int64_t>());
  for (Rng* rng : {&rng_, &action_rng_, &init_rng_, &shuffle_rng_}) in.get_rng(*rng);
  for (int k = 0; k < envs_.size(); ++k) {
    in.get_environment(envs_.copy(k));
    in.get_rng(envs_.rng(k));
  }
  const auto running = in.get_vector<double>(), window = in.get_vector<double>();
  if (static_cast<int>(running.size()) != envs_.size()) in.fail("episode returns of another number of copies");
  returns_.restore(running, window, static_cast<long>(in.get_value<std::int64_t>()));
  const auto blocks = in.get_value<std::int64_t>();
  if (blocks != iteration_) in.fail("a network of another size");
  const int n = network_.block_size(), actions = network_.action_count();
  Eigen::MatrixXf weights_t;
  Eigen::VectorXf bias;
  for (int k = 0; k < blocks; ++k) {
    in.get_matrix(weights_t, network_.block_input_size(k), n);
    in.get_matrix(bias, n, 1);
    network_.add_block(weights_t, bias);
  }
  Eigen::MatrixXf q_weights, sum_weights;
  Eigen::VectorXf q_bias, sum_bias;
  in.get_matrix(q_weights, actions, network_.feature_size());
  in.get_matrix(q_bias, actions, 1);
  in.get_matrix(sum_weights, actions, network_.feature_size());
  in.get_matrix(sum_bias, actions, 1);
  network_.set_heads(q_weights, q_bias, sum_weights, sum_bias);
  pending_ = in.get_vector<int>();
  ended_ = in.get_vector<char>();
  if (static_cast<int>(pending_.size()) != envs_.size() || static_cast<int>(ended_.size()) != envs_.size())
    in.fail("collection state of another number of copies");
  has_pending_ = in.get_value<bool>();
}

}  // namespace micarl
