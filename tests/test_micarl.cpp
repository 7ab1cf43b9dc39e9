// MicaRL against its own mathematics (paper Alg. 1, Eqs. 1-4; paper/settings.md, sections 1-2): the heads, the closed-form
// policy update, frozen units, gradients, targets, initialisation, and the sampling semantics.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "micarl/cascade_q_network.hpp"
#include "micarl/delta_model.hpp"
#include "micarl/micarl.hpp"
#include "micarl/micarl_kernels.hpp"
#include "common/policy_stats.hpp"
#include "io/run_log.hpp"
#include "delta_model_checks.hpp"

using namespace micarl;

namespace {

MicaRLSettings small_settings() {
  MicaRLSettings s;
  s.block_size = 3;
  s.samples = 600;
  s.epochs = 3;
  s.batch = 32;
  s.envs = 4;
  return s;
}

// Random CartPole-like observations (obs x m).
Eigen::MatrixXf random_states(int rows, int m, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXf x(rows, m);
  for (int j = 0; j < m; ++j)
    for (int r = 0; r < rows; ++r) x(r, j) = static_cast<float>(rng.uniform(-1.5, 1.5));
  return x;
}

Eigen::MatrixXf padded(const Eigen::MatrixXf& w, int cols) {
  Eigen::MatrixXf out = Eigen::MatrixXf::Zero(w.rows(), cols);
  out.leftCols(w.cols()) = w;
  return out;
}

Eigen::MatrixXf features_of(const CascadeQNetwork& net, const Eigen::MatrixXf& states) {
  Eigen::MatrixXf phi(net.feature_size(), states.cols());
  net.features(states, phi);
  return phi;
}

Eigen::MatrixXf heads(const CascadeQNetwork& net, const Eigen::MatrixXf& states, bool sum) {
  const Eigen::MatrixXf phi = features_of(net, states);
  Eigen::MatrixXf out(net.action_count(), states.cols());
  if (sum)
    net.sum_values(phi, out);
  else
    net.q_values(phi, out);
  return out;
}

}  // namespace

TEST_CASE("the sum head is the explicit sum of copies of every past Q head") {
  MicaRL agent("CartPole-v1", small_settings(), 7);
  std::vector<CascadeQNetwork> copies;  // the network after each iteration: its Q head is Q_i
  for (int i = 0; i < 5; ++i) {
    agent.iterate();
    copies.push_back(agent.network());
  }
  const CascadeQNetwork& net = agent.network();
  REQUIRE(net.blocks() == 5);
  // Weights: the running sum of the zero-padded Q heads, in the same order, is bit for bit the head.
  Eigen::MatrixXf explicit_sum = Eigen::MatrixXf::Zero(net.action_count(), net.feature_size());
  Eigen::VectorXf explicit_bias = Eigen::VectorXf::Zero(net.action_count());
  for (const auto& c : copies) {
    explicit_sum += padded(c.q_weights(), net.feature_size());
    explicit_bias += c.q_bias();
  }
  CHECK((explicit_sum.array() == net.sum_weights().array()).all());
  CHECK((explicit_bias.array() == net.sum_bias().array()).all());
  CHECK(net.q_weights().cwiseAbs().maxCoeff() > 0);
  // Outputs: sum head(s) = sum_k Q_k(s), each Q_k evaluated by its own copy of the network.
  const Eigen::MatrixXf states = random_states(net.input_size(), 50, 3);
  Eigen::MatrixXf sum_q = Eigen::MatrixXf::Zero(net.action_count(), states.cols());
  for (const auto& c : copies) sum_q += heads(c, states, false);
  const Eigen::MatrixXf sum_head = heads(net, states, true);
  CHECK((sum_head - sum_q).cwiseAbs().maxCoeff() <= 1e-4f * (1 + sum_q.cwiseAbs().maxCoeff()));
}

TEST_CASE("pi_{i+1} ∝ pi_i exp(eta Q_i) at random states (closed form of Eq. 1)") {
  MicaRLSettings s = small_settings();
  s.eta = 0.7;
  MicaRL agent("CartPole-v1", s, 11);
  agent.iterate();
  agent.iterate();
  const CascadeQNetwork before = agent.network();
  Eigen::MatrixXf states = random_states(before.input_size(), 40, 5);
  Eigen::MatrixXf log_old(before.action_count(), states.cols()), log_new(before.action_count(), states.cols());
  agent.log_policy(states, log_old);
  agent.iterate();
  agent.log_policy(states, log_new);
  const Eigen::MatrixXf q = heads(agent.network(), states, false);  // Q_i, the new Q head
  double largest = 0, spread = 0;
  for (int j = 0; j < states.cols(); ++j) {
    // log pi_{i+1}(a|s) - log pi_i(a|s) - eta Q_i(s, a) must not depend on a.
    const Eigen::ArrayXd c = (log_new.col(j) - log_old.col(j)).cast<double>().array() - s.eta * q.col(j).cast<double>().array();
    spread = std::max(spread, c.maxCoeff() - c.minCoeff());
    largest = std::max(largest, (s.eta * q.col(j).cast<double>()).cwiseAbs().maxCoeff());
  }
  CHECK(largest > 1e-3);  // the update is not trivial
  CHECK(spread < 1e-4 * (1 + largest));
}

TEST_CASE("an iteration leaves every old weight and every old feature bit for bit unchanged") {
  MicaRL agent("CartPole-v1", small_settings(), 13);
  agent.iterate();
  agent.iterate();
  const CascadeQNetwork before = agent.network();
  const Eigen::MatrixXf states = random_states(before.input_size(), 33, 8);
  const Eigen::MatrixXf old_phi = features_of(before, states);
  agent.iterate();
  const CascadeQNetwork& after = agent.network();
  REQUIRE(after.blocks() == before.blocks() + 1);
  for (int k = 0; k < before.blocks(); ++k) {
    CHECK((after.block_weights_t(k).array() == before.block_weights_t(k).array()).all());
    CHECK((after.block_bias(k).array() == before.block_bias(k).array()).all());
  }
  const Eigen::MatrixXf new_phi = features_of(after, states);
  CHECK((new_phi.topRows(before.feature_size()).array() == old_phi.array()).all());
  // The old features stored for training are phi_{i-1} of the states, as the network computes
  // them (computed there in batches of K states, so equal up to the products' rounding).
  agent.collect_transitions();
  Eigen::MatrixXf stored = agent.state_features().leftCols(20);
  Eigen::MatrixXf recomputed = stored;
  after.complete_features(recomputed);
  CHECK((stored - recomputed).cwiseAbs().maxCoeff() < 1e-5f);
}

TEST_CASE("the analytic gradients of the new block and the delta head match central finite differences") {
  // Narrow (kernels of micarl_kernels.hpp, with a tail after the last SIMD packet) and wide
  // (Eigen's products) trainable parts, both activations.
  struct Shape { int d, n, actions, batch; };
  for (const Shape shape : {Shape{37, 4, 3, 6}, Shape{21, 22, 3, 7}})
  for (Activation act : {Activation::tanh, Activation::relu}) {
    CAPTURE(activation_name(act));
    CAPTURE(shape.n);
    const int d = shape.d, n = shape.n, actions = shape.actions, batch = shape.batch;
    DeltaModel<double> model(d, n, actions, act);
    CHECK(model.narrow() == (n + actions < DeltaModel<double>::kNarrow));
    Rng rng(21);
    Eigen::VectorXd theta(model.parameter_count());
    for (auto& v : theta) v = rng.uniform(-0.8, 0.8);  // a non-zero delta head: the block gets a gradient
    Eigen::MatrixXd x(d, batch);
    for (auto& v : x.reshaped()) v = rng.uniform(-1, 1);
    std::vector<int> a(batch);
    std::vector<double> t(batch);
    for (int j = 0; j < batch; ++j) a[j] = rng.uniform_int(actions), t[j] = rng.uniform(-2, 2);
    Eigen::VectorXd grad(theta.size());
    const double loss_d = model.loss_and_gradient(theta.data(), x, a.data(), t.data(), grad.data());
    CHECK(micarl::testing::worst_gradient_error(model, theta, x, a, t, grad) < 1e-5);
    // Every part of the layout receives a gradient (block weights, block bias, head, head bias).
    CHECK(model.block_weights_t(grad.data()).cwiseAbs().maxCoeff() > 1e-6);
    CHECK(model.block_bias(grad.data()).cwiseAbs().maxCoeff() > 1e-6);
    CHECK(model.delta_old_t(grad.data()).cwiseAbs().maxCoeff() > 1e-6);
    CHECK(model.delta_new(grad.data()).cwiseAbs().maxCoeff() > 1e-6);
    CHECK(model.delta_bias(grad.data()).cwiseAbs().maxCoeff() > 1e-6);
    // The float instance used in training is the same code: it agrees with double to float accuracy.
    DeltaModel<float> model_f(d, n, actions, act);
    micarl::testing::check_float_agrees(model_f, theta, x, a, t, loss_d, grad);
    // delta(s, .) from values() is the forward pass of the loss.
    Eigen::MatrixXd delta(actions, batch);
    model.values(theta.data(), x, delta);
    double direct = 0;
    for (int j = 0; j < batch; ++j) direct += (delta(a[j], j) - t[j]) * (delta(a[j], j) - t[j]) / batch;
    CHECK(direct == doctest::Approx(loss_d).epsilon(1e-12));
  }
}

TEST_CASE("the training kernels compute the products they stand for") {
  Rng rng(31);
  for (int length : {1, 15, 16, 37, 160}) {
    CAPTURE(length);
    const int nx = 11, nw = 13;
    Eigen::MatrixXf x(length, nx), w(length, nw), g(nx, nw);
    for (auto* m : {&x, &w, &g})
      for (auto& v : m->reshaped()) v = static_cast<float>(rng.uniform(-1, 1));
    std::vector<const float*> columns(nx);
    for (int c = 0; c < nx; ++c) columns[c] = x.col(c).data();
    Eigen::MatrixXf dots(nx, nw), outer(length, nw);
    kernels::dot_products<float>(length, nx, columns.data(), nw, w.data(), length, dots.data(), 1, nx, true);
    kernels::outer_products<float>(length, nx, columns.data(), nw, g.data(), nx, outer.data(), length);
    const Eigen::MatrixXf dots_ref = x.transpose() * w, outer_ref = x * g;
    CHECK((dots - dots_ref).cwiseAbs().maxCoeff() < 1e-5f * length);
    CHECK((outer - outer_ref).cwiseAbs().maxCoeff() < 1e-5f * nx);
  }
}

TEST_CASE("features of a few states (kernels) and of many (Eigen) agree") {
  MicaRL agent("CartPole-v1", small_settings(), 41);
  for (int i = 0; i < 3; ++i) agent.iterate();
  const CascadeQNetwork& net = agent.network();
  const Eigen::MatrixXf states = random_states(net.input_size(), 40, 9);
  const Eigen::MatrixXf many = features_of(net, states);
  for (int j = 0; j < 40; j += 5) {
    const Eigen::MatrixXf few = features_of(net, states.middleCols(j, 5));
    CHECK((few - many.middleCols(j, 5)).cwiseAbs().maxCoeff() < 1e-5f);
  }
}

TEST_CASE("targets of Eq. 3 on a hand-made batch: terminated stops the bootstrap, truncated does not") {
  // Three stored states, two actions. Q_{i-1} and delta^{e-1} at each state:
  Eigen::MatrixXf q(2, 3), delta(2, 3);
  q << 1.0f, 2.0f, 3.0f,
       4.0f, 5.0f, 6.0f;
  delta << 0.5f, -0.25f, 0.125f,
           1.0f, 2.0f, -1.0f;
  Transitions t;
  t.add(0, 1, 1.0f, 1, 0, false);  // ordinary step; a' = 0 drawn at s' = 1
  t.add(1, 0, 1.0f, 2, 1, false);  // truncated at the time limit: still bootstraps, a' = 1 at s' = 2
  t.add(2, 1, -1.0f, 0, 1, true);  // terminated: no bootstrap
  std::vector<float> targets(3);
  compute_targets(t, q, delta, 0.9f, targets.data());
  CHECK(targets[0] == doctest::Approx(1.0 + 0.9 * (2.0 - 0.25) - 4.0));
  CHECK(targets[1] == doctest::Approx(1.0 + 0.9 * (6.0 - 1.0) - 2.0));
  CHECK(targets[2] == doctest::Approx(-1.0 - 6.0));
}

TEST_CASE("collection: a' is drawn at s' and executed next, truncation bootstraps, episodes continue across iterations") {
  MicaRLSettings s = small_settings();
  s.envs = 1;  // the paper's single-environment sampling
  s.samples = 300;
  MicaRL agent("CartPole-v1", s, 17);
  agent.environments().copy(0).set_elapsed_steps(495);  // the time limit (500) comes after 5 steps
  agent.collect_transitions();
  const Transitions& t = agent.transitions();
  REQUIRE(t.size() == 300);
  CHECK(t.terminated[4] == 0);           // step 500 truncates: not terminated
  CHECK(t.next_state[4] != t.state[5]);  // a new episode starts from a reset state
  int terminated = 0, within = 0;
  for (int k = 0; k + 1 < t.size(); ++k) {
    if (k == 4 || t.terminated[k]) {
      terminated += t.terminated[k];
      CHECK(t.next_state[k] != t.state[k + 1]);
      continue;
    }
    // Within an episode s' is the next s and a' the action executed next.
    CHECK(t.next_state[k] == t.state[k + 1]);
    CHECK(t.next_action[k] == t.action[k + 1]);
    ++within;
  }
  CHECK(terminated > 3);  // random CartPole episodes end by termination
  CHECK(within > 200);
  // Targets: the truncated step bootstraps, a terminated step does not (delta^0 = 0 here).
  agent.add_block();
  Eigen::VectorXf targets;
  agent.targets(targets);
  const auto q = agent.old_q_values();
  for (int k = 0; k < t.size(); ++k) {
    const float expected = t.reward[k] + (t.terminated[k] ? 0.0f : 0.99f * q(t.next_action[k], t.next_state[k])) -
                           q(t.action[k], t.state[k]);
    CHECK(targets[k] == doctest::Approx(expected));
  }
  // The next iteration starts where this one stopped, with the a' already drawn.
  const int last = t.size() - 1;
  const bool ended = t.terminated[last] != 0;
  Eigen::VectorXf last_next = agent.state_features().col(t.next_state[last]).head(4);
  const int last_action = t.next_action[last];
  agent.fit_delta();
  agent.merge();
  agent.collect_transitions();
  if (!ended) {
    CHECK((agent.state_features().col(agent.transitions().state[0]).head(4).array() == last_next.array()).all());
    CHECK(agent.transitions().action[0] == last_action);
  }
}

TEST_CASE("the new units' pre-activations start centered and within ±1 on the iteration's states") {
  // --scale-states all: over every stored state; s: over the transitions' states s only (a
  // subset, so the other states may fall outside ±1 and the mean over all is not zero).
  for (const bool over_s : {false, true}) {
    CAPTURE(over_s);
    MicaRLSettings s = small_settings();
    s.block_size = 6;
    s.scale_over_s = over_s;
    MicaRL agent("CartPole-v1", s, 19);
    agent.iterate();
    agent.collect_transitions();
    agent.add_block();
    auto& model = agent.delta_model();
    float* theta = agent.delta_parameters().data();
    const Eigen::MatrixXf all = agent.state_features();
    const Eigen::MatrixXf states = over_s ? Eigen::MatrixXf(all(Eigen::all, agent.transitions().state)) : all;
    REQUIRE(states.cols() == (over_s ? agent.transitions().size() : all.cols()));
    Eigen::MatrixXf u = states.transpose() * model.block_weights_t(theta);
    u.rowwise() += model.block_bias(theta).transpose();
    Eigen::MatrixXf u_all = all.transpose() * model.block_weights_t(theta);
    u_all.rowwise() += model.block_bias(theta).transpose();
    bool some_mean_differs = false;
    for (int j = 0; j < s.block_size; ++j) {
      CAPTURE(j);
      CHECK(std::abs(u.col(j).cast<double>().mean()) < 1e-5);
      CHECK(u.col(j).cwiseAbs().maxCoeff() <= 1.0f + 1e-5f);
      // the scale is set by the largest |w . phi|: exactly 1/2 before the bias
      const Eigen::VectorXf wphi = u.col(j).array() - model.block_bias(theta)[j];
      CHECK(wphi.cwiseAbs().maxCoeff() == doctest::Approx(0.5).epsilon(1e-5));
      some_mean_differs |= std::abs(u_all.col(j).cast<double>().mean()) > 1e-4;
    }
    CHECK(some_mean_differs == over_s);  // the two choices do give different units
    // The delta head starts at zero: delta^0 = 0.
    CHECK(model.delta_old_t(theta).cwiseAbs().maxCoeff() == 0);
    CHECK(model.delta_new(theta).cwiseAbs().maxCoeff() == 0);
    CHECK(model.delta_bias(theta).cwiseAbs().maxCoeff() == 0);
  }
}

TEST_CASE("a NaN in the network stops the run with Divergence") {
  MicaRL agent("CartPole-v1", small_settings(), 23);
  CascadeQNetwork& net = agent.mutable_network();
  Eigen::MatrixXf w = Eigen::MatrixXf::Constant(net.feature_size(), net.block_size(), std::nanf(""));
  net.add_block(w, Eigen::VectorXf::Zero(net.block_size()));
  CHECK_THROWS_AS(agent.iterate(), Divergence);
}

TEST_CASE("a short CartPole run learns well beyond a random policy") {
  MicaRLSettings s;  // the paper's settings, 12 iterations (a random policy averages about 22)
  MicaRL agent("CartPole-v1", s, 1);
  double last = 0;
  for (int i = 0; i < 12; ++i) last = agent.iterate().reward;
  CHECK(last > 200);
  // pi_{i+1} on fresh episodes, sampled, as the eval_reward column does it
  Rng rng(99);
  const Eigen::MatrixXf probe = random_states(4, 3, 1);
  int actions[3];
  agent.act(probe, actions, rng);
  for (int a : actions) CHECK((a == 0 || a == 1));
}

TEST_CASE("the logged entropy and KL are those of pi_{i+1} against pi_i over the iteration's states") {
  MicaRLSettings s = small_settings();
  s.eta = 2.0;
  MicaRL agent("CartPole-v1", s, 29);
  agent.iterate();
  const CascadeQNetwork before = agent.network();
  const IterationResult r = agent.iterate();
  const Transitions& t = agent.transitions();
  Eigen::MatrixXf states(before.input_size(), t.size());
  for (int k = 0; k < t.size(); ++k) states.col(k) = agent.state_features().col(t.state[k]).head(before.input_size());
  Eigen::MatrixXf logits_old = heads(before, states, true) * static_cast<float>(s.eta);
  Eigen::MatrixXf log_old(before.action_count(), t.size()), log_new(before.action_count(), t.size());
  log_softmax_columns(logits_old, log_old);
  agent.log_policy(states, log_new);
  CHECK(r.entropy == doctest::Approx(mean_normalized_entropy(log_new)).epsilon(1e-4));
  CHECK(r.kl == doctest::Approx(mean_kl(log_new, log_old)).epsilon(1e-3));
  CHECK(r.kl > 1e-4);
  CHECK(r.entropy < 0.999);
  CHECK(r.hidden == 2 * s.block_size);
  CHECK(r.steps == 2L * s.samples);
}
