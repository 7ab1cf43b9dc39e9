// A2C's returns, advantage normalisation, policy gradient, and the logged entropy, KL and loss.
#include <doctest/doctest.h>

#include <cmath>
#include <tuple>

#include "baselines/a2c.hpp"
#include "common/policy_stats.hpp"

using namespace micarl;

TEST_CASE("A2C returns: discounted backwards, reset at a done inside the batch, no bootstrap at its end") {
  const float rewards[5] = {1, 2, 3, 4, 5};
  const float dones[5] = {0, 1, 0, 0, 0};
  float returns[5];
  discounted_returns(rewards, dones, 5, 0.5, returns);
  CHECK(returns[4] == doctest::Approx(5));                // batch end: nothing bootstrapped
  CHECK(returns[3] == doctest::Approx(4 + 0.5 * 5));
  CHECK(returns[2] == doctest::Approx(3 + 0.5 * 6.5));
  CHECK(returns[1] == doctest::Approx(2));                // done: the episode's last reward only
  CHECK(returns[0] == doctest::Approx(1 + 0.5 * 2));
}

TEST_CASE("A2C advantages: zero mean, unbiased (N-1) standard deviation, +1e-8") {
  Eigen::VectorXf a(4);
  a << 1, 2, 3, 4;
  normalize_advantages(a);
  const double std_unbiased = std::sqrt(5.0 / 3.0);  // not sqrt(5/4)
  CHECK(a[0] == doctest::Approx(-1.5 / std_unbiased).epsilon(1e-6));
  CHECK(a[3] == doctest::Approx(1.5 / std_unbiased).epsilon(1e-6));
  CHECK(a.sum() == doctest::Approx(0).epsilon(1e-6));
  // With a spread of the order of 1e-8, the added 1e-8 shows: +-1e-8 / (sqrt(2) 1e-8 + 1e-8).
  Eigen::VectorXf tiny(2);
  tiny << 0, 2e-8f;
  normalize_advantages(tiny);
  CHECK(tiny[1] == doctest::Approx(1e-8 / (std::sqrt(2.0) * 1e-8 + 1e-8)).epsilon(1e-4));
  CHECK(tiny[0] == doctest::Approx(-tiny[1]).epsilon(1e-6));
}

TEST_CASE("A2C policy loss gradient matches finite differences of mean(-log pi(a|s) A - 0.01 H)") {
  Rng rng(11);
  const int k = 3, n = 5;
  Eigen::MatrixXf logits(k, n), grad(k, n);
  for (int i = 0; i < logits.size(); ++i) logits.data()[i] = static_cast<float>(rng.uniform(-2, 2));
  Eigen::VectorXf adv(n);
  for (int j = 0; j < n; ++j) adv[j] = static_cast<float>(rng.uniform(-1.5, 1.5));
  const int actions[n] = {0, 2, 1, 1, 0};
  const double coef = 0.01;
  const double loss = policy_loss_and_gradient(logits, actions, adv, coef, grad);

  // The loss from its definition.
  Eigen::MatrixXf lp(k, n);
  log_softmax_columns(logits, lp);
  double expected = 0;
  for (int j = 0; j < n; ++j) {
    double h = 0;
    for (int a = 0; a < k; ++a) h -= std::exp(lp(a, j)) * lp(a, j);
    expected += -lp(actions[j], j) * adv[j] - coef * h;
  }
  CHECK(loss == doctest::Approx(expected / n).epsilon(1e-5));

  Eigen::MatrixXf scratch(k, n);
  double worst = 0;
  for (int i = 0; i < logits.size(); ++i) {
    Eigen::MatrixXf up = logits, down = logits;
    const float h = 1e-2f;
    up.data()[i] += h;
    down.data()[i] -= h;
    const double fd = (policy_loss_and_gradient(up, actions, adv, coef, scratch) -
                       policy_loss_and_gradient(down, actions, adv, coef, scratch)) / (2 * h);
    worst = std::max(worst, std::abs(fd - grad.data()[i]));
  }
  CHECK(worst < 2e-5);  // the gradients are of order 0.1
  // The entropy term matters: with a larger coefficient the gradient changes.
  Eigen::MatrixXf grad_big(k, n);
  policy_loss_and_gradient(logits, actions, adv, 1.0, grad_big);
  CHECK((grad_big - grad).cwiseAbs().maxCoeff() > 1e-2f);
}

TEST_CASE("A2C update: one every batch, entropy and KL of the policy after vs before it, critic error") {
  A2cSettings s;
  s.batch_size = 50;
  A2c a2c("CartPole-v1", s, 4);
  CHECK(a2c.hidden_units() == 256);
  for (int t = 0; t < 49; ++t) a2c.step();
  CHECK(a2c.updates() == 0);
  const Mlp policy_before = a2c.policy();
  const Mlp value_before = a2c.value();
  a2c.step();
  CHECK(a2c.updates() == 1);
  CHECK(a2c.policy().parameters() != policy_before.parameters());
  CHECK(a2c.value().parameters() != value_before.parameters());

  // Entropy and KL(new || old) over the batch's states.
  const Eigen::MatrixXf& states = a2c.batch_states();
  MlpWorkspace ws;
  Eigen::MatrixXf old_lp(2, 50), new_lp(2, 50);
  policy_before.forward(states, ws);
  log_softmax_columns(ws.output(), old_lp);
  a2c.policy().forward(states, ws);
  log_softmax_columns(ws.output(), new_lp);
  // The critic's squared error against the returns, before its update.
  value_before.forward(states, ws);
  const double critic = (a2c.batch_returns() - ws.output().row(0).transpose()).squaredNorm() / 50;

  // The critic's gradient is that of 0.5 mean (V - R)^2: dLoss/dV = (V - R) / n.
  const Eigen::MatrixXf dv = (ws.output().row(0) - a2c.batch_returns().transpose()) / 50.0f;
  Eigen::VectorXf expected_grad(value_before.parameter_count());
  value_before.backward(dv, ws, expected_grad);
  CHECK((a2c.last_value_gradient() - expected_grad).cwiseAbs().maxCoeff() < 1e-6f * (1 + expected_grad.cwiseAbs().maxCoeff()));
  // The advantages the actor used were normalised.
  CHECK(a2c.batch_advantages().mean() == doctest::Approx(0).epsilon(1e-5));
  CHECK(std::sqrt((a2c.batch_advantages().array() - a2c.batch_advantages().mean()).square().sum() / 49) == doctest::Approx(1).epsilon(1e-4));

  const RunRow row = a2c.take_window();
  CHECK(row.entropy == doctest::Approx(mean_normalized_entropy(new_lp)).epsilon(1e-6));
  CHECK(row.kl == doctest::Approx(mean_kl(new_lp, old_lp)).epsilon(1e-4));
  CHECK(row.kl > 0);
  CHECK(row.entropy > 0.5);
  CHECK(row.entropy < 1);
  CHECK(row.loss == doctest::Approx(critic).epsilon(1e-5));

  // The returns are those of the batch's rewards (1 per CartPole step) and dones.
  Eigen::VectorXf ones = Eigen::VectorXf::Ones(50), expected(50);
  discounted_returns(ones.data(), a2c.batch_dones().data(), 50, 0.99, expected.data());
  CHECK((a2c.batch_returns() - expected).cwiseAbs().maxCoeff() < 1e-5f);
  CHECK(a2c.batch_returns()[49] == doctest::Approx(1.0));
}

TEST_CASE("A2C's _last columns: the window's last update, not the window mean nor the first update") {
  A2cSettings s;
  s.batch_size = 20;
  // One run three times over (take_window changes nothing else): one window of three updates,
  // windows of one and two, windows of two and one. A window of one update has its values as means.
  A2c three("CartPole-v1", s, 6), one_two("CartPole-v1", s, 6), two_one("CartPole-v1", s, 6);
  const auto window = [](A2c& a2c, int updates) {
    for (int t = 0; t < updates * 20; ++t) a2c.step();
    return a2c.take_window();
  };
  const RunRow row = window(three, 3), first = window(one_two, 1), middle_mean = window(one_two, 2);
  window(two_one, 2);
  const RunRow last = window(two_one, 1);
  CHECK(row.loss_last == last.loss);
  CHECK(row.entropy_last == last.entropy);
  CHECK(row.kl_last == last.kl);
  CHECK(row.loss == doctest::Approx((first.loss + 2 * middle_mean.loss) / 3).epsilon(1e-12));
  CHECK(row.entropy == doctest::Approx((first.entropy + 2 * middle_mean.entropy) / 3).epsilon(1e-12));
  // Not the window mean, not the first update (these differ by more than rounding).
  using Triple = std::tuple<double, double, double>;  // last, window mean, first update
  for (const auto& [last_value, mean, first_value] : {Triple{row.loss_last, row.loss, first.loss},
                                                      Triple{row.entropy_last, row.entropy, first.entropy},
                                                      Triple{row.kl_last, row.kl, first.kl}}) {
    CHECK(std::abs(last_value - mean) > 1e-6 * std::abs(last_value));
    CHECK(std::abs(last_value - first_value) > 1e-6 * std::abs(last_value));
  }
  // A window of one update: the _last columns equal the means; without an update: loss 0, the rest nan.
  CHECK(last.loss_last == last.loss);
  CHECK(last.kl_last == last.kl);
  const RunRow empty = three.take_window();
  CHECK(empty.loss_last == 0);
  CHECK(std::isnan(empty.entropy_last));
  CHECK(std::isnan(empty.kl_last));
}

TEST_CASE("A2C defaults are the authors' settings") {
  const A2cSettings s;
  CHECK(s.policy_hidden == std::vector<int>{64, 64});
  CHECK(s.value_hidden == std::vector<int>{64, 64});
  CHECK(s.optimizer.kind == "rmsprop");
  CHECK(s.optimizer.lr == 7e-4);
  CHECK(s.gamma == 0.99);
  CHECK(s.batch_size == 200);
  CHECK(s.entropy_coef == 0.01);
  CHECK(s.value_coef == 0.5);
}
