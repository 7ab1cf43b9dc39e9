// --fan-in m (the fixed fan-in cascade of Sec. 4's "future work"; paper/settings.md): a new block
// reads the inputs and the m most recent hidden units only; the heads read every feature.
// Checked against the full cascade (a fan-in at least the hidden units is it, bit for bit) and
// against a plain double-precision reference written here from the definition, stage by stage.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/policy_stats.hpp"
#include "micarl/cascade_q_network.hpp"
#include "micarl/delta_model.hpp"
#include "micarl/micarl.hpp"
#include "micarl/micarl_limits.hpp"
#include "delta_model_checks.hpp"

using namespace micarl;

namespace {

Eigen::MatrixXf random_matrix(int rows, int cols, Rng& rng, double scale = 1) {
  Eigen::MatrixXf m(rows, cols);
  for (auto& v : m.reshaped()) v = static_cast<float>(rng.uniform(-scale, scale));
  return m;
}

// The rows a fan-in block k reads, from the definition: the d inputs, then hidden units
// [max(0, k n - m), k n), as indices into phi_{k-1}.
std::vector<int> rows_read(int d, int n, int k, int m) {
  std::vector<int> rows;
  for (int r = 0; r < d; ++r) rows.push_back(r);
  for (int u = std::max(0, k * n - m); u < k * n; ++u) rows.push_back(d + u);
  return rows;
}

// phi(s) in double, block by block, each reading its rows_read (std::tanh).
Eigen::MatrixXd reference_features(const CascadeQNetwork& net, const Eigen::MatrixXf& states, int m) {
  const int d = net.input_size(), n = net.block_size();
  Eigen::MatrixXd phi = Eigen::MatrixXd::Zero(net.feature_size(), states.cols());
  phi.topRows(d) = states.cast<double>();
  for (int k = 0; k < net.blocks(); ++k) {
    const std::vector<int> rows = rows_read(d, n, k, m);
    REQUIRE(static_cast<int>(rows.size()) == net.block_input_size(k));
    const Eigen::MatrixXd inputs = phi(rows, Eigen::all);
    phi.middleRows(d + k * n, n) =
        ((net.block_weights_t(k).cast<double>().transpose() * inputs).colwise() + net.block_bias(k).cast<double>())
            .array().tanh().matrix();
  }
  return phi;
}

MicaRLSettings small_settings(int fan_in) {
  MicaRLSettings s;
  s.block_size = 3;
  s.samples = 600;
  s.epochs = 3;
  s.batch = 32;
  s.envs = 4;
  s.fan_in = fan_in;
  return s;
}

bool same_network(const CascadeQNetwork& a, const CascadeQNetwork& b) {
  if (a.blocks() != b.blocks()) return false;
  for (int k = 0; k < a.blocks(); ++k)
    if (a.block_weights_t(k).rows() != b.block_weights_t(k).rows() ||
        (a.block_weights_t(k).array() != b.block_weights_t(k).array()).any() ||
        (a.block_bias(k).array() != b.block_bias(k).array()).any())
      return false;
  return (a.q_weights().array() == b.q_weights().array()).all() && (a.sum_weights().array() == b.sum_weights().array()).all() &&
         (a.q_bias().array() == b.q_bias().array()).all() && (a.sum_bias().array() == b.sum_bias().array()).all();
}

}  // namespace

TEST_CASE("fan-in: block k reads the inputs and the last m hidden units; a fan-in of all its units is the full cascade") {
  const CascadeQNetwork full(4, 2, 10, Activation::tanh), fan(4, 2, 10, Activation::tanh, 25);
  for (int k = 0; k < 6; ++k) {
    CAPTURE(k);
    CHECK(full.block_input_size(k) == 4 + 10 * k);
    CHECK(fan.block_input_size(k) == 4 + std::min(25, 10 * k));
    CHECK(fan.block_recent_first(k) == 4 + 10 * k - std::min(25, 10 * k));
    CHECK(full.block_recent_first(k) == 4);  // one range: the input and every unit
  }
  CHECK_THROWS_AS(CascadeQNetwork(4, 2, 10, Activation::tanh, -2), std::invalid_argument);
}

TEST_CASE("fan-in network: features of few states (kernels) and many (Eigen) are the two-range formula") {
  for (int m : {0, 5, 12, 1000}) {
    CAPTURE(m);
    Rng rng(31 + m);
    CascadeQNetwork net(6, 3, 5, Activation::tanh, m);
    for (int k = 0; k < 8; ++k) {
      const int rows = net.block_input_size(net.blocks());
      net.add_block(random_matrix(rows, 5, rng, 1 / std::sqrt(double(rows))), random_matrix(5, 1, rng, 0.1));
    }
    // The frozen blocks' size: sum over blocks of (input + min(m, k n) + 1) n.
    double expected = 0;
    for (int k = 0; k < 8; ++k) expected += (6 + std::min(m, 5 * k) + 1) * 5.0;
    CHECK(net.frozen_parameters() == expected);
    for (int states : {1, 7, 40, 61}) {
      CAPTURE(states);
      const Eigen::MatrixXf s = random_matrix(6, states, rng, 1.5);
      Eigen::MatrixXf phi(net.feature_size(), states);
      net.features(s, phi);
      CHECK((phi.cast<double>() - reference_features(net, s, m)).cwiseAbs().maxCoeff() < 1e-5);
    }
  }
}

TEST_CASE("fan-in block: forward pass is the explicit formula, gradient matches finite differences, float agrees") {
  // Narrow (the kernels of micarl_kernels.hpp) and wide (Eigen's products) trainable parts; a
  // block reading the inputs only (recent = 0) and one reading inputs and recent units.
  struct Shape { int d, n, actions, batch; BlockInputs in; };
  for (const Shape shape : {Shape{37, 4, 3, 6, {5, 20, 9}}, Shape{41, 22, 3, 7, {6, 23, 18}}, Shape{29, 4, 2, 5, {6, 6, 0}}})
  for (Activation act : {Activation::tanh, Activation::relu}) {
    CAPTURE(shape.n);
    CAPTURE(activation_name(act));
    const int d = shape.d, n = shape.n, actions = shape.actions, batch = shape.batch;
    DeltaModel<double> model(d, n, actions, act, shape.in);
    CHECK_FALSE(model.reads_all());
    CHECK(model.parameter_count() == Eigen::Index(shape.in.size()) * n + Eigen::Index(d) * actions + n + actions * n + actions);
    Rng rng(41);
    Eigen::VectorXd theta(model.parameter_count());
    for (auto& v : theta) v = rng.uniform(-0.8, 0.8);
    Eigen::MatrixXd x(d, batch);
    for (auto& v : x.reshaped()) v = rng.uniform(-1, 1);
    std::vector<int> a(batch);
    std::vector<double> t(batch);
    for (int j = 0; j < batch; ++j) a[j] = rng.uniform_int(actions), t[j] = rng.uniform(-2, 2);

    // The definition: h = act(W_b [x_head; x_recent] + b_b), delta = W_do x + W_dn h + b_d.
    std::vector<int> rows;
    for (int r = 0; r < shape.in.head; ++r) rows.push_back(r);
    for (int r = 0; r < shape.in.recent; ++r) rows.push_back(shape.in.recent_first + r);
    const Eigen::MatrixXd wb = model.block_weights_t(theta.data());  // (d_b x n)
    Eigen::MatrixXd u = (wb.transpose() * x(rows, Eigen::all)).colwise() + Eigen::VectorXd(model.block_bias(theta.data()));
    const Eigen::MatrixXd h = act == Activation::tanh ? Eigen::MatrixXd(u.array().tanh()) : Eigen::MatrixXd(u.array().max(0.0));
    const Eigen::MatrixXd expected = (Eigen::MatrixXd(model.delta_old_t(theta.data())).transpose() * x +
                                      Eigen::MatrixXd(model.delta_new(theta.data())) * h).colwise() +
                                     Eigen::VectorXd(model.delta_bias(theta.data()));
    Eigen::MatrixXd delta(actions, batch);
    model.values(theta.data(), x, delta);
    CHECK((delta - expected).cwiseAbs().maxCoeff() < 1e-12);

    Eigen::VectorXd grad(theta.size());
    const double loss = model.loss_and_gradient(theta.data(), x, a.data(), t.data(), grad.data());
    double direct = 0;
    for (int j = 0; j < batch; ++j) direct += (expected(a[j], j) - t[j]) * (expected(a[j], j) - t[j]) / batch;
    CHECK(loss == doctest::Approx(direct).epsilon(1e-12));
    CHECK(micarl::testing::worst_gradient_error(model, theta, x, a, t, grad) < 1e-5);
    CHECK(model.block_weights_t(grad.data()).cwiseAbs().maxCoeff() > 1e-6);
    CHECK(model.delta_old_t(grad.data()).cwiseAbs().maxCoeff() > 1e-6);

    DeltaModel<float> model_f(d, n, actions, act, shape.in);
    micarl::testing::check_float_agrees(model_f, theta, x, a, t, loss, grad);
  }
  CHECK_THROWS_AS(DeltaModel<float>(10, 3, 2, Activation::tanh, BlockInputs{4, 8, 5}), std::invalid_argument);  // past the rows
}

TEST_CASE("a fan-in at least the number of hidden units is the full cascade, bit for bit") {
  // 5 iterations of n = 3: 12 hidden units before the last block. Fan-in 12 and 1000 read every
  // unit at every block; each agent must give the same rows and the same weights as the default.
  MicaRL full("CartPole-v1", small_settings(CascadeQNetwork::kAllUnits), 9);
  MicaRL exact("CartPole-v1", small_settings(12), 9), large("CartPole-v1", small_settings(1000), 9);
  for (int i = 0; i < 5; ++i) {
    const IterationResult a = full.iterate(), b = exact.iterate(), c = large.iterate();
    for (const IterationResult* r : {&b, &c}) {
      CHECK(r->loss == a.loss);
      CHECK(r->entropy == a.entropy);
      CHECK(r->kl == a.kl);
      CHECK(r->reward == a.reward);
    }
  }
  CHECK(same_network(full.network(), exact.network()));
  CHECK(same_network(full.network(), large.network()));
  // A smaller fan-in is another network.
  MicaRL small("CartPole-v1", small_settings(4), 9);
  for (int i = 0; i < 5; ++i) small.iterate();
  CHECK_FALSE(same_network(full.network(), small.network()));
  CHECK(small.network().block_input_size(4) == 4 + 4);
}

TEST_CASE("one MicaRL iteration with a small fan-in, stage by stage against a plain double reference") {
  // n = 3, fan-in 4: from the third block on, a block reads the inputs and 4 of its 6+ units.
  const int m = 4;
  MicaRL agent("CartPole-v1", small_settings(m), 12);
  for (int i = 0; i < 3; ++i) agent.iterate();
  const CascadeQNetwork before = agent.network();
  const int d_in = before.input_size(), n = before.block_size(), actions = before.action_count();

  agent.collect_transitions();
  const int states = agent.state_count();
  const Eigen::MatrixXf raw = agent.state_features().topRows(d_in);
  // Stage 1, phi_{i-1} and Q_{i-1} at the iteration's states.
  const Eigen::MatrixXd phi = reference_features(before, raw, m);
  CHECK((agent.state_features().topRows(before.feature_size()).cast<double>() - phi).cwiseAbs().maxCoeff() < 1e-5);
  const Eigen::MatrixXd q_old = (before.q_weights().cast<double>() * phi).colwise() + before.q_bias().cast<double>();
  CHECK((agent.old_q_values().cast<double>() - q_old).cwiseAbs().maxCoeff() < 1e-4 * (1 + q_old.cwiseAbs().maxCoeff()));

  // Stage 2, the new block's weights scaled over its own inputs (rows_read) and centred.
  const std::vector<int> rows = rows_read(d_in, n, before.blocks(), m);
  Rng rng(77);
  const Eigen::MatrixXf w0 = random_matrix(static_cast<int>(rows.size()), n, rng, 0.5), b0 = random_matrix(n, 1, rng, 0.5);
  agent.add_block(w0, b0);
  DeltaModel<float>& model = agent.delta_model();
  REQUIRE_FALSE(model.reads_all());
  const Eigen::MatrixXd u = phi(rows, Eigen::all).transpose() * w0.cast<double>();  // (states x n)
  for (int j = 0; j < n; ++j) {
    const double scale = 1 / (2 * u.col(j).cwiseAbs().maxCoeff());
    CHECK((model.block_weights_t(agent.delta_parameters().data()).col(j).cast<double>() - w0.col(j).cast<double>() * scale)
              .cwiseAbs().maxCoeff() < 1e-6);
    CHECK(model.block_bias(agent.delta_parameters().data())[j] == doctest::Approx(-u.col(j).mean() * scale).epsilon(1e-5));
  }

  // Stage 3, every epoch's targets (Eq. 3) from the previous epoch's delta, in double.
  const Transitions& tr = agent.transitions();
  const double gamma = agent.settings().gamma;
  Eigen::VectorXf theta_before = agent.delta_parameters();  // delta^0 = 0
  const auto reference_delta = [&](const Eigen::VectorXf& theta_f) {  // (A x states)
    const float* theta = theta_f.data();
    const Eigen::MatrixXd wb = model.block_weights_t(theta).cast<double>();
    const Eigen::VectorXd bb = model.block_bias(theta).cast<double>(), bd = model.delta_bias(theta).cast<double>();
    const Eigen::MatrixXd h = ((wb.transpose() * phi(rows, Eigen::all)).colwise() + bb).array().tanh().matrix();
    const Eigen::MatrixXd wdo = model.delta_old_t(theta).topRows(before.feature_size()).cast<double>();
    const Eigen::MatrixXd wdn = model.delta_new(theta).cast<double>();
    return Eigen::MatrixXd((wdo.transpose() * phi + wdn * h).colwise() + bd);
  };
  int epochs_seen = 0;
  double worst_target = 0;
  agent.set_epoch_observer([&](int, const Eigen::VectorXf& targets, double) {
    const Eigen::MatrixXd delta = reference_delta(theta_before);
    for (int k = 0; k < tr.size(); ++k) {
      const int s = tr.state[k], sn = tr.next_state[k];
      const double boot = tr.terminated[k] ? 0 : gamma * (q_old(tr.next_action[k], sn) + delta(tr.next_action[k], sn));
      const double expected = tr.reward[k] + boot - q_old(tr.action[k], s);
      worst_target = std::max(worst_target, std::abs(targets[k] - expected));
    }
    theta_before = agent.delta_parameters();
    ++epochs_seen;
  });
  agent.fit_delta();
  CHECK(epochs_seen == agent.settings().epochs);
  CHECK(worst_target < 1e-3);
  CHECK(reference_delta(agent.delta_parameters()).cwiseAbs().maxCoeff() > 1e-4);  // training moved delta

  // Stage 4, merge: the block joins as trained; Q_i = Q_{i-1} + delta^E and the sum head adds Q_i.
  const Eigen::VectorXf trained = agent.delta_parameters();
  const Eigen::MatrixXd delta_e = reference_delta(trained);
  IterationResult result;
  agent.finish_iteration(result);
  const CascadeQNetwork& after = agent.network();
  REQUIRE(after.blocks() == before.blocks() + 1);
  CHECK((after.block_weights_t(before.blocks()).array() == model.block_weights_t(trained.data()).array()).all());
  for (int k = 0; k < before.blocks(); ++k)  // frozen blocks untouched
    CHECK((after.block_weights_t(k).array() == before.block_weights_t(k).array()).all());
  const Eigen::MatrixXd phi_new = reference_features(after, raw, m);
  const Eigen::MatrixXd q_new = (after.q_weights().cast<double>() * phi_new).colwise() + after.q_bias().cast<double>();
  const Eigen::MatrixXd sum_old = (before.sum_weights().cast<double>() * phi).colwise() + before.sum_bias().cast<double>();
  const Eigen::MatrixXd sum_new = (after.sum_weights().cast<double>() * phi_new).colwise() + after.sum_bias().cast<double>();
  const double scale = 1 + q_old.cwiseAbs().maxCoeff();
  CHECK((q_new - (q_old + delta_e)).cwiseAbs().maxCoeff() < 1e-4 * scale);
  CHECK((sum_new - (sum_old + q_new)).cwiseAbs().maxCoeff() < 1e-4 * (1 + sum_old.cwiseAbs().maxCoeff()));

  // Stage 5, acting: log pi_{i+1} at the states is the softmax of eta times that sum head.
  Eigen::MatrixXf log_pi(actions, states);
  agent.log_policy(raw, log_pi);
  const double eta = agent.settings().eta;
  for (int s = 0; s < states; ++s) {
    const Eigen::VectorXd z = eta * sum_new.col(s);
    const double top = z.maxCoeff();
    const double log_norm = top + std::log((z.array() - top).exp().sum());
    for (int a = 0; a < actions; ++a) CHECK(std::abs(log_pi(a, s) - (z[a] - log_norm)) < 1e-4);
  }
}

TEST_CASE("fan-in: an iteration's acting and training cost grow linearly with the iteration, the full cascade's quadratically") {
  // The cost model's products: with fan-in 50 the 300th iteration costs about 3 times the 100th
  // (every feature's head weights), the full cascade's acting about 9 times (with its training,
  // linear, more than 5 times in all).
  MicaRLSettings s;
  s.block_size = 50;
  const auto iteration_cost = [&](int fan_in, int i) {
    s.fan_in = fan_in;
    s.iterations = i;
    const double through_i = micarl_run_seconds(s, 6, 3);
    s.iterations = i - 1;
    return through_i - micarl_run_seconds(s, 6, 3);
  };
  const double fan_ratio = iteration_cost(50, 300) / iteration_cost(50, 100);
  const double full_ratio = iteration_cost(CascadeQNetwork::kAllUnits, 300) / iteration_cost(CascadeQNetwork::kAllUnits, 100);
  CHECK(fan_ratio < 3.1);
  CHECK(full_ratio > 5);
  // And the memory guard counts the smaller network: the frozen blocks' 1.1e8 floats become
  // 8.4e5 (the feature store, 1.7e8 floats, is the same for both).
  s.iterations = 300;
  s.fan_in = 50;
  const double fan_bytes = micarl_memory_bytes(s, 6, 3);
  s.fan_in = CascadeQNetwork::kAllUnits;
  const double full_bytes = micarl_memory_bytes(s, 6, 3);
  CHECK(full_bytes - fan_bytes > 4 * 1.1e8);
  CHECK(full_bytes - fan_bytes < 4 * 1.2e8);
}
