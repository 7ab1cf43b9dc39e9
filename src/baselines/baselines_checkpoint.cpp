// The baselines' state between two rows, for checkpoints (src/io/checkpoint.hpp): networks,
// optimizer moments, random streams, the environment, the replay memory (DQN) or the batch
// being filled (A2C), the episode returns and the window's sums and last update. Workspaces are
// not saved: every forward pass rewrites them.
#include "baselines/a2c.hpp"
#include "io/checkpoint.hpp"
#include "baselines/dqn.hpp"

namespace micarl {

namespace {

void save_returns(CheckpointWriter& out, const EpisodeReturns& returns) {
  out.put_vector(returns.running());
  out.put_vector(returns.window());
  out.put_value<std::int64_t>(returns.episodes());
}

void load_returns(CheckpointReader& in, EpisodeReturns& returns) {
  const auto running = in.get_vector<double>(), window = in.get_vector<double>();
  if (running.size() != returns.running().size()) in.fail("episode returns of another number of copies");
  returns.restore(running, window, static_cast<long>(in.get_value<std::int64_t>()));
}

void load_parameters(CheckpointReader& in, Mlp& network) {
  in.get_matrix(network.parameters(), network.parameter_count(), 1);
}

}  // namespace

void save_optimizer(CheckpointWriter& out, Optimizer& optimizer) {
  out.put_matrix(optimizer.rmsprop().square_average());
  out.put_matrix(optimizer.adam().first_moment());
  out.put_matrix(optimizer.adam().second_moment());
  out.put_value<std::int64_t>(optimizer.adam().steps());
}

void load_optimizer(CheckpointReader& in, Optimizer& optimizer) {
  Eigen::ArrayXf square_avg, m, v;
  in.get_matrix(square_avg, optimizer.rmsprop().square_average().size(), 1);
  in.get_matrix(m, optimizer.adam().first_moment().size(), 1);
  in.get_matrix(v, optimizer.adam().second_moment().size(), 1);
  optimizer.rmsprop().restore(square_avg);
  optimizer.adam().restore(m, v, static_cast<long>(in.get_value<std::int64_t>()));
}

void UpdateWindow::save(CheckpointWriter& out) const {
  for (double x : {loss_sum_, entropy_sum_, kl_sum_, loss_last_, entropy_last_, kl_last_}) out.put_value(x);
  out.put_value<std::int64_t>(updates_);
}

void UpdateWindow::load(CheckpointReader& in) {
  for (double* x : {&loss_sum_, &entropy_sum_, &kl_sum_, &loss_last_, &entropy_last_, &kl_last_}) *x = in.get_value<double>();
  updates_ = static_cast<long>(in.get_value<std::int64_t>());
}

void Dqn::save(CheckpointWriter& out) {
  out.put_value<std::int64_t>(steps_);
  out.put_value<std::int64_t>(updates_);
  window_.save(out);
  out.put_environment(*env_);
  for (const Rng* rng : {&env_rng_, &init_rng_, &action_rng_, &sample_rng_, &evaluation_rng_}) out.put_rng(*rng);
  out.put_matrix(online_.parameters());
  out.put_matrix(target_.parameters());
  save_optimizer(out, optimizer_);
  const TransitionBuffer::Contents memory = buffer_.contents();
  out.put_matrix(*memory.states);
  out.put_matrix(*memory.next_states);
  out.put_matrix(*memory.actions);
  out.put_matrix(*memory.rewards);
  out.put_matrix(*memory.dones);
  out.put_value<std::int32_t>(*memory.next);
  out.put_value<std::int32_t>(*memory.size);
  save_returns(out, returns_);
}

void Dqn::load(CheckpointReader& in) {
  steps_ = static_cast<long>(in.get_value<std::int64_t>());
  updates_ = static_cast<long>(in.get_value<std::int64_t>());
  window_.load(in);
  in.get_environment(*env_);
  for (Rng* rng : {&env_rng_, &init_rng_, &action_rng_, &sample_rng_, &evaluation_rng_}) in.get_rng(*rng);
  load_parameters(in, online_);
  load_parameters(in, target_);
  load_optimizer(in, optimizer_);
  const TransitionBuffer::Contents memory = buffer_.contents();
  const Eigen::Index rows = memory.states->rows(), capacity = buffer_.capacity();
  in.get_matrix(*memory.states, rows, capacity);
  in.get_matrix(*memory.next_states, rows, capacity);
  in.get_matrix(*memory.actions, capacity, 1);
  in.get_matrix(*memory.rewards, capacity, 1);
  in.get_matrix(*memory.dones, capacity, 1);
  *memory.next = in.get_value<std::int32_t>();
  *memory.size = in.get_value<std::int32_t>();
  if (*memory.next < 0 || *memory.next >= capacity || *memory.size < 0 || *memory.size > capacity)
    in.fail("a replay memory position out of range");
  load_returns(in, returns_);
}

void A2c::save(CheckpointWriter& out) {
  out.put_value<std::int64_t>(steps_);
  out.put_value<std::int64_t>(updates_);
  out.put_value<std::int32_t>(filled_);
  window_.save(out);
  out.put_environment(*env_);
  for (const Rng* rng : {&env_rng_, &init_rng_, &action_rng_, &evaluation_rng_, &evaluation_action_rng_}) out.put_rng(*rng);
  out.put_matrix(policy_.parameters());
  out.put_matrix(value_.parameters());
  save_optimizer(out, policy_optimizer_);
  save_optimizer(out, value_optimizer_);
  // The batch being filled: an update may straddle two rows.
  out.put_matrix(states_);
  out.put_matrix(actions_);
  out.put_matrix(rewards_);
  out.put_matrix(dones_);
  save_returns(out, returns_);
}

void A2c::load(CheckpointReader& in) {
  steps_ = static_cast<long>(in.get_value<std::int64_t>());
  updates_ = static_cast<long>(in.get_value<std::int64_t>());
  filled_ = in.get_value<std::int32_t>();
  if (filled_ < 0 || filled_ >= settings_.batch_size) in.fail("a batch position out of range");
  window_.load(in);
  in.get_environment(*env_);
  for (Rng* rng : {&env_rng_, &init_rng_, &action_rng_, &evaluation_rng_, &evaluation_action_rng_}) in.get_rng(*rng);
  load_parameters(in, policy_);
  load_parameters(in, value_);
  load_optimizer(in, policy_optimizer_);
  load_optimizer(in, value_optimizer_);
  const Eigen::Index n = settings_.batch_size;
  in.get_matrix(states_, states_.rows(), n);
  in.get_matrix(actions_, n, 1);
  in.get_matrix(rewards_, n, 1);
  in.get_matrix(dones_, n, 1);
  load_returns(in, returns_);
}

}  // namespace micarl
