// MicaRL's iteration (Alg. 1): its four steps and the statistics of the new policy. The command
// that runs it (`train --algo micarl`) is micarl_command.cpp; its checkpoint, micarl_checkpoint.cpp.
#include "micarl/micarl.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "common/policy_stats.hpp"
#include "io/run_log.hpp"  // Divergence

namespace micarl {

// ---------------------------------------------------------------------------------------------
// Transitions and the targets of Eq. 3

void Transitions::clear() {
  state.clear(), action.clear(), next_state.clear(), next_action.clear(), reward.clear(), terminated.clear();
}

void Transitions::add(int s, int a, float r, int s_next, int a_next, bool term) {
  state.push_back(s), action.push_back(a), reward.push_back(r);
  next_state.push_back(s_next), next_action.push_back(a_next), terminated.push_back(term ? 1 : 0);
}

void compute_targets(const Transitions& t, const Eigen::Ref<const Eigen::MatrixXf>& q_old,
                     const Eigen::Ref<const Eigen::MatrixXf>& delta, float gamma, float* targets) {
  for (int k = 0; k < t.size(); ++k) {
    // Eq. 3: T = r + gamma (1 - terminated) (Q_{i-1} + delta^{e-1})(s', a') - Q_{i-1}(s, a).
    // A truncated episode is not terminated: its last transition still bootstraps.
    const int sn = t.next_state[k], an = t.next_action[k];
    const float bootstrap = t.terminated[k] ? 0.0f : gamma * (q_old(an, sn) + delta(an, sn));
    targets[k] = t.reward[k] + bootstrap - q_old(t.action[k], t.state[k]);
  }
}

// ---------------------------------------------------------------------------------------------
// The agent

MicaRL::MicaRL(const std::string& env_id, const MicaRLSettings& settings, std::uint64_t seed)
    : settings_(settings),
      env_id_(env_id),
      rng_(seed),
      action_rng_(rng_.split()),
      init_rng_(rng_.split()),
      shuffle_rng_(rng_.split()),
      envs_(env_id, settings.envs, rng_),
      network_(envs_.observation_size(), envs_.action_count(), settings.block_size, settings.activation, settings.fan_in),
      returns_(settings.envs),
      current_(settings.envs),
      pending_(settings.envs),
      ended_(settings.envs, 0),
      products_(settings.bf16) {
  AdamSettings adam;
  adam.lr = settings.lr;  // betas (0.9, 0.999), eps 1e-8: PyTorch's defaults
  adam.one_minus_beta_in_double = settings.adam_one_minus_beta_in_double;
  adam_ = Adam(0, adam);
}

Rng MicaRL::split_rng() { return rng_.split(); }

int MicaRL::sample(const float* sum_head, Rng& rng) const {
  const int actions = network_.action_count();
  const float eta = static_cast<float>(settings_.eta);
  float top = eta * sum_head[0];
  for (int a = 1; a < actions; ++a) top = std::max(top, eta * sum_head[a]);
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 64, 1> w(actions);
  for (int a = 0; a < actions; ++a) w[a] = std::exp(static_cast<double>(eta * sum_head[a] - top));
  return rng.categorical(w, actions);  // pi_i(a|s) ∝ exp(eta * sum_{k<i} Q_k(s, a))  (Eq. 2)
}

void MicaRL::ensure_capacity(int columns) {
  if (store_.reserve(columns, state_count_)) sum_old_.conservativeResize(Eigen::NoChange, store_.capacity());
}

void MicaRL::complete_columns(int first, int count) {
  auto columns = store_.all().middleCols(first, count);
  network_.complete_features(columns);                               // phi_{i-1}(s)
  columns.bottomRows(store_.rows() - network_.feature_size()).setZero();  // the padding rows
  auto logits = sum_old_.middleCols(first, count);
  network_.sum_values(columns, logits);                              // sum_{k<i} Q_k(s, .)
  if (!logits.allFinite()) throw Divergence("the sum head is not finite at a visited state");
}

// ---------------------------------------------------------------------------------------------
// Alg. 1, step 1: "Collect NB_SAMP transitions (s, a, r, s', a') following pi_i", the policy of Eq. 2
// (sample() above), storing phi_{i-1} and the sum head of every state visited.

void MicaRL::collect_transitions() {
  const int copies = envs_.size(), samples = settings_.samples;
  transitions_.clear();
  // phi_{i-1} of every state of the iteration, one column each: the copies' current states
  // first (episodes continue across iterations), then every s' as it is reached and every reset
  // state. s' of one step is s of the next, so each state is computed once.
  // Room for the last iteration's features from the start.
  store_.start(network_.feature_size(), samples + copies + std::max(64, samples / 8),
               network_.input_size() + Eigen::Index(settings_.iterations) * settings_.block_size);
  sum_old_.resize(network_.action_count(), store_.capacity());
  state_count_ = 0;
  for (int k = 0; k < copies; ++k) {
    if (ended_[k]) envs_.reset(k);  // an episode ended at the last step of the previous iteration
    envs_.observe(k, store_.column(k));
    current_[k] = k;
  }
  complete_columns(0, copies);
  state_count_ = copies;
  for (int k = 0; k < copies; ++k)
    if (!has_pending_ || ended_[k]) {  // a new episode: its first action is drawn at the reset state
      pending_[k] = sample(sum_old_.col(k).data(), action_rng_);  // (pi_1 is uniform: both heads are zero)
      ended_[k] = false;
    }
  has_pending_ = true;
  // Otherwise the first action of each copy is the a' drawn at the end of the last iteration.

  // Rounds: every copy makes one step, except that a copy whose episode has just ended starts a
  // new one instead (reset, and its first action drawn at the reset state). Each round is one
  // batch of exactly `copies` new states through the cascade.
  std::vector<Step> results(copies);
  std::vector<char> stepped(copies);
  for (int t = 0; t < samples;) {
    const int first = state_count_;
    ensure_capacity(first + copies);
    int count = 0, steps = 0;
    for (int k = 0; k < copies; ++k) {
      stepped[k] = false;
      if (ended_[k]) {
        envs_.reset(k);
      } else if (t + steps < samples) {  // exactly NB_SAMP transitions: the last round may be partial
        results[k] = envs_.copy(k).step(pending_[k]);
        stepped[k] = true;
        ++steps;
      } else {
        continue;
      }
      envs_.observe(k, store_.column(first + count));  // s' (also when the episode ended)
      ++count;
    }
    complete_columns(first, count);  // one batched pass through the cascade
    state_count_ += count;
    for (int k = 0, column = first; k < copies; ++k) {
      if (!stepped[k] && !ended_[k]) continue;
      const int a_next = sample(sum_old_.col(column).data(), action_rng_);  // a' ~ pi_i(.|s')
      if (stepped[k]) {
        const Step& r = results[k];
        transitions_.add(current_[k], pending_[k], static_cast<float>(r.reward), column, a_next, r.terminated);
        returns_.add(k, r.reward, r.done());
        ended_[k] = r.done();
      } else {
        ended_[k] = false;  // the reset state: a_next is the new episode's first action
      }
      current_[k] = column;  // within an episode a' is the action executed next
      pending_[k] = a_next;
      ++column;
    }
    t += steps;
  }
  steps_ += samples;
  old_q_at_states();
}

void MicaRL::old_q_at_states() {
  // Q_{i-1} at every state, once for the whole iteration, and at each (s, a) and (s', a').
  q_old_.resize(network_.action_count(), state_count_);
  network_.q_values(state_features(), q_old_);
  const int n = transitions_.size();
  q_sa_.resize(n);
  q_next_.resize(n);
  for (int k = 0; k < n; ++k) {
    q_sa_[k] = q_old_(transitions_.action[k], transitions_.state[k]);
    q_next_[k] = q_old_(transitions_.next_action[k], transitions_.next_state[k]);
  }
}

void MicaRL::set_iteration_data(const Eigen::Ref<const Eigen::MatrixXf>& states, const Transitions& transitions) {
  const int m = static_cast<int>(states.cols());
  if (states.rows() != network_.input_size()) throw std::invalid_argument("set_iteration_data: one observation per column");
  for (int k = 0; k < transitions.size(); ++k)
    if (std::min(transitions.state[k], transitions.next_state[k]) < 0 ||
        std::max(transitions.state[k], transitions.next_state[k]) >= m)
      throw std::invalid_argument("set_iteration_data: a transition names a state that is not given");
  // The store as collect_transitions() lays it out: phi_{i-1} of each state, rows padded to 16.
  store_.start(network_.feature_size(), m, network_.feature_size());
  sum_old_.resize(network_.action_count(), store_.capacity());
  for (int k = 0; k < m; ++k) store_.all().col(k).head(network_.input_size()) = states.col(k);
  state_count_ = 0;
  complete_columns(0, m);
  state_count_ = m;
  transitions_ = transitions;
  old_q_at_states();
}

// ---------------------------------------------------------------------------------------------
// Alg. 1, step 2: "Add n neurons to the current Cascade-NN" (their initialisation: paper/settings.md,
// section 2), with delta^0 = 0.

void MicaRL::start_block() {
  // The trainable part reads the store's rows (the padding rows are zero and their weights stay
  // zero: their gradient is zero). With a fan-in the block reads the input rows and those of the
  // last fan_in hidden units only (the delta head still reads every row).
  const int rows = static_cast<int>(store_.rows()), k = network_.blocks();
  const int recent = network_.block_recent_units(k);
  const BlockInputs inputs = recent == network_.hidden_units()
                                 ? BlockInputs::all(rows)
                                 : BlockInputs{network_.input_size(), network_.block_recent_first(k), recent};
  model_ = DeltaModel<float>(rows, settings_.block_size, network_.action_count(), settings_.activation, inputs);
  theta_.setZero(model_.parameter_count());  // the delta head starts at zero: delta^0 = 0
  grad_.setZero(theta_.size());
}

void MicaRL::add_block() {
  const int d = network_.block_input_size(network_.blocks()), n = settings_.block_size;  // the features it reads
  start_block();

  // PyTorch's default for nn.Linear(d, n): weights and bias uniform in ±1/sqrt(fan_in).
  auto w = model_.block_weights_t(theta_.data());  // one column per unit
  auto b = model_.block_bias(theta_.data());
  const double bound = 1 / std::sqrt(static_cast<double>(d));
  for (int j = 0; j < n; ++j)
    for (int f = 0; f < d; ++f) w(f, j) = static_cast<float>(init_rng_.uniform(-bound, bound));
  for (int j = 0; j < n; ++j) b[j] = static_cast<float>(init_rng_.uniform(-bound, bound));
  scale_block();
}

void MicaRL::add_block(const Eigen::Ref<const Eigen::MatrixXf>& initial_weights_t,
                       const Eigen::Ref<const Eigen::VectorXf>& initial_bias) {
  const int d = network_.block_input_size(network_.blocks()), n = settings_.block_size;
  if (initial_weights_t.rows() != d || initial_weights_t.cols() != n || initial_bias.size() != n)
    throw std::invalid_argument("add_block: initial weights (the features the block reads x n) and bias (n)");
  start_block();
  model_.block_weights_t(theta_.data()).topRows(d) = initial_weights_t;
  model_.block_bias(theta_.data()) = initial_bias;
  scale_block();
}

void MicaRL::scale_block() {
  const int n = settings_.block_size;
  auto w = model_.block_weights_t(theta_.data());
  auto b = model_.block_bias(theta_.data());
  // paper/settings.md, section 2 (the authors' code): each unit's w is divided by 2 max_s |w . phi(s)| over this iteration's states and
  // its bias set to -mean_s(w . phi(s)): pre-activations start centered, within ±1. "This
  // iteration's states": every stored one, or (--scale-states s) the transitions' states s.
  const Eigen::MatrixXf u = block_pre_activations(settings_.scale_over_s ? &transitions_.state : nullptr);
  for (int j = 0; j < n; ++j) {
    const float top = u.col(j).cwiseAbs().maxCoeff();
    const float scale = top > 0 ? 1.0f / (2.0f * top) : 1.0f;
    w.col(j) *= scale;
    const double mean = u.col(j).cast<double>().mean() * scale;
    b[j] = static_cast<float>(-mean);
  }
}

Eigen::MatrixXf MicaRL::block_pre_activations(const std::vector<int>* states) const {
  const DeltaModel<float>& model = model_;
  const auto w = model.block_weights_t(theta_.data());
  const auto x = state_features();
  if (model.reads_all())
    return states ? Eigen::MatrixXf(x(Eigen::all, *states).transpose() * w) : Eigen::MatrixXf(x.transpose() * w);
  // A fan-in block: over its own inputs, the input rows and the recent units' rows.
  const BlockInputs& in = model.block_inputs();
  const auto product = [&](const auto& columns) {
    Eigen::MatrixXf u = columns.topRows(in.head).transpose() * w.topRows(in.head);
    u.noalias() += columns.middleRows(in.recent_first, in.recent).transpose() * w.bottomRows(in.recent);
    return u;
  };
  return states ? product(x(Eigen::all, *states)) : product(x);
}

// ---------------------------------------------------------------------------------------------
// Alg. 1, step 3: for each epoch e = 1..E, the targets of Eq. 3 with delta^{e-1}, then delta^e by one
// SGD pass (Adam) on the loss of Eq. 4. The products: DeltaProducts (delta_products.hpp).

void MicaRL::delta_values(Eigen::Ref<Eigen::MatrixXf> out) {
  products_.values(model_, theta_.data(), store_, state_count_, out);
}

void MicaRL::targets(Eigen::VectorXf& out) {
  delta_.resize(network_.action_count(), state_count_);
  delta_values(delta_);
  out.resize(transitions_.size());
  compute_targets(transitions_, q_old_, delta_, static_cast<float>(settings_.gamma), out.data());
}

double MicaRL::fit_delta() {
  const int count = transitions_.size(), batch = settings_.batch;
  const int batches = count / batch;  // the last incomplete minibatch is dropped
  order_.resize(count);
  std::iota(order_.begin(), order_.end(), 0);
  batch_states_.resize(batch);
  batch_actions_.resize(batch);
  batch_targets_.resize(batch);
  targets_.resize(count);
  delta_.resize(network_.action_count(), state_count_);
  products_.start_iteration(model_, theta_.data(), store_, state_count_);  // bf16: the store rounded
  double last_loss = 0;
  for (int epoch = 1; epoch <= settings_.epochs; ++epoch) {
    // Alg. 1, targets (Eq. 3) for every transition with delta^{e-1} (delta^0 = 0).
    if (epoch == 1)
      delta_.setZero();
    else
      delta_values(delta_);
    compute_targets(transitions_, q_old_, delta_, static_cast<float>(settings_.gamma), targets_.data());

    // Alg. 1, "obtain delta^e by SGD": one pass of Adam over shuffled minibatches on the loss of Eq. 4,
    // a fresh Adam state every epoch.
    adam_.resize(theta_.size());
    if (fixed_orders_.empty())
      for (int k = count - 1; k > 0; --k) std::swap(order_[k], order_[shuffle_rng_.uniform_int(k + 1)]);
    else
      order_ = fixed_orders_.at(epoch - 1);  // a test's order (set_minibatch_orders)
    if (static_cast<int>(order_.size()) != count) throw std::invalid_argument("fit_delta: an order of another length");
    double total = 0;
    for (int m = 0; m < batches; ++m) {
      for (int j = 0; j < batch; ++j) {
        const int t = order_[m * batch + j];
        batch_states_[j] = transitions_.state[t];
        batch_actions_[j] = transitions_.action[t];
        batch_targets_[j] = targets_[t];
      }
      total += products_.sgd_step(model_, theta_.data(), store_, batch_states_.data(), batch, batch_actions_.data(),
                                  batch_targets_.data(), grad_.data(), adam_);
    }
    last_loss = batches ? total / batches : 0;
    if (!std::isfinite(last_loss))
      throw Divergence("the loss is not finite at iteration " + std::to_string(iteration_ + 1) +
                       ", epoch " + std::to_string(epoch));
    if (epoch_observer_) epoch_observer_(epoch, targets_, last_loss);
  }
  return last_loss;
}

// ---------------------------------------------------------------------------------------------
// Alg. 1, step 4: "Set Q_i = Q_{i-1} + delta^E"; the sum head adds Q_i, which defines pi_{i+1} (Eq. 2).

void MicaRL::merge() {
  const int d = network_.feature_size(), n = model_.block_size(), actions = model_.actions();
  // The trained block joins the cascade, frozen from now on (without the store's padding rows).
  const int reads = network_.block_input_size(network_.blocks());
  network_.add_block(model_.block_weights_t(theta_.data()).topRows(reads), model_.block_bias(theta_.data()));
  // delta_i = W_delta phi_i(s) + b_delta with W_delta = [W_do, W_dn] over phi_i = [phi_{i-1}; h_i].
  Eigen::MatrixXf delta_weights(actions, d + n);
  delta_weights.leftCols(d) = model_.delta_old_t(theta_.data()).topRows(d).transpose();
  delta_weights.rightCols(n) = model_.delta_new(theta_.data());
  // Alg. 1: Q_i = Q_{i-1} + delta^E; Eq. 2: the sum head adds Q_i.
  network_.merge(delta_weights, model_.delta_bias(theta_.data()));
  if (!network_.heads_finite())
    throw Divergence("the heads are not finite after iteration " + std::to_string(iteration_ + 1));
  ++iteration_;
}

// ---------------------------------------------------------------------------------------------
// One iteration: the four steps, then the statistics of pi_{i+1} ∝ pi_i exp(eta Q_i) (Eq. 1).

IterationResult MicaRL::iterate() {
  IterationResult out;
  collect_transitions();
  out.reward = returns_.mean();  // pi_i's rollouts, before the update
  add_block();
  out.loss = fit_delta();
  finish_iteration(out);
  return out;
}

void MicaRL::set_minibatch_orders(std::vector<std::vector<int>> orders) {
  for (const auto& order : orders) {
    std::vector<int> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    for (int k = 0; k < static_cast<int>(sorted.size()); ++k)
      if (sorted[k] != k) throw std::invalid_argument("set_minibatch_orders: each order is a permutation of the transitions");
  }
  fixed_orders_ = std::move(orders);
}

void MicaRL::set_epoch_observer(std::function<void(int, const Eigen::VectorXf&, double)> observer) {
  epoch_observer_ = std::move(observer);
}

void MicaRL::finish_iteration(IterationResult& out, Eigen::MatrixXf* log_old_out, Eigen::MatrixXf* log_new_out) {
  // delta^E at every state, for the statistics of the new policy below.
  delta_.resize(network_.action_count(), state_count_);
  delta_values(delta_);
  merge();

  // pi_{i+1} ∝ pi_i exp(eta Q_i) with Q_i = Q_{i-1} + delta^E, over the iteration's states s.
  const int count = transitions_.size(), actions = network_.action_count();
  const float eta = static_cast<float>(settings_.eta);
  Eigen::MatrixXf logits_old(actions, count), logits_new(actions, count);
  for (int k = 0; k < count; ++k) {
    const int s = transitions_.state[k];
    logits_old.col(k) = eta * sum_old_.col(s);
    logits_new.col(k) = eta * (sum_old_.col(s) + q_old_.col(s) + delta_.col(s));
  }
  Eigen::MatrixXf log_old(actions, count), log_new(actions, count);
  log_softmax_columns(logits_old, log_old);
  log_softmax_columns(logits_new, log_new);
  out.entropy = mean_normalized_entropy(log_new);
  out.kl = mean_kl(log_new, log_old);
  out.steps = steps_;
  out.hidden = network_.hidden_units();
  if (log_old_out) *log_old_out = log_old;
  if (log_new_out) *log_new_out = log_new;
}

void MicaRL::log_policy(const Eigen::Ref<const Eigen::MatrixXf>& observations, Eigen::Ref<Eigen::MatrixXf> out) const {
  Eigen::MatrixXf phi(network_.feature_size(), observations.cols());
  network_.features(observations, phi);
  Eigen::MatrixXf logits(network_.action_count(), observations.cols());
  network_.sum_values(phi, logits);
  logits *= static_cast<float>(settings_.eta);
  log_softmax_columns(logits, out);
}

void MicaRL::act(const Eigen::Ref<const Eigen::MatrixXf>& observations, int* actions, Rng& rng) const {
  Eigen::MatrixXf phi(network_.feature_size(), observations.cols());
  network_.features(observations, phi);
  Eigen::MatrixXf logits(network_.action_count(), observations.cols());
  network_.sum_values(phi, logits);
  for (Eigen::Index j = 0; j < observations.cols(); ++j) actions[j] = sample(logits.col(j).data(), rng);
}

}  // namespace micarl
