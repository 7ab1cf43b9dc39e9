// DQN's schedule, targets, done handling, loss and soft target update (paper/settings.md, section 6).
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "baselines/dqn.hpp"

using namespace micarl;

namespace {

// Settings under which every minibatch is 200 copies of the last transition (a replay memory of
// one) and nothing updates but gradient_step().
DqnSettings one_transition() {
  DqnSettings s;
  s.learning_starts = 1'000'000;  // no automatic updates
  s.buffer_size = 1;
  return s;
}

// Q(s, a) of the online network on that transition, and its target r + 0.99 (1 - done) max_a
// Q_target(s', a): the loss the next gradient step must report is (q - y)^2.
struct QAndTarget {
  double q, y;
};
QAndTarget q_and_target(Dqn& dqn) {
  const TransitionBuffer& b = dqn.buffer();
  const int i = b.last_index();
  MlpWorkspace ws;
  dqn.target().forward(b.next_state(i), ws);
  const double y = b.reward(i) + 0.99 * (1 - b.done(i)) * ws.output().col(0).maxCoeff();
  dqn.online().forward(b.state(i), ws);
  return {ws.output()(b.action(i), 0), y};
}

}  // namespace

TEST_CASE("DQN epsilon: 1.0 -> 0.1 linearly over the first 20 000 steps counted from 0") {
  const DqnSettings s;
  CHECK(dqn_epsilon(s, 0) == doctest::Approx(1.0));
  CHECK(dqn_epsilon(s, 5000) == doctest::Approx(0.775));  // already when learning starts
  CHECK(dqn_epsilon(s, 10000) == doctest::Approx(0.55));
  CHECK(dqn_epsilon(s, 19999) == doctest::Approx(0.1 + 0.9 / 20000));
  CHECK(dqn_epsilon(s, 20000) == doctest::Approx(0.1));
  CHECK(dqn_epsilon(s, 1'000'000) == doctest::Approx(0.1));
}

TEST_CASE("DQN defaults are the authors' settings") {
  const DqnSettings s;
  CHECK(s.hidden == std::vector<int>{64, 64});
  CHECK(s.optimizer.kind == "rmsprop");
  CHECK(s.optimizer.lr == 7e-4);
  CHECK(s.optimizer.alpha == 0.99);
  CHECK(s.optimizer.eps == 1e-8);
  CHECK(s.gamma == 0.99);
  CHECK(s.batch_size == 200);
  CHECK(s.buffer_size == 10000);
  CHECK(s.learning_starts == 5000);
  CHECK(s.epsilon_decay_steps == 20000);
  CHECK(s.train_interval == 10);
  CHECK(s.gradient_steps == 10);
  CHECK(s.tau == 0.005);
}

TEST_CASE("DQN learning starts at step 5 010 with 10 gradient steps every 10 environment steps") {
  Dqn dqn("CartPole-v1", DqnSettings{}, 1);
  const Eigen::VectorXf initial = dqn.online().parameters();
  for (int t = 0; t < 5009; ++t) dqn.step();
  CHECK(dqn.total_steps() == 5009);
  CHECK(dqn.gradient_steps_done() == 0);
  CHECK(dqn.online().parameters() == initial);
  CHECK(dqn.buffer().size() == 5009);
  dqn.step();  // step 5 010
  CHECK(dqn.gradient_steps_done() == 10);
  CHECK(dqn.online().parameters() != initial);
  for (int t = 0; t < 9; ++t) dqn.step();
  CHECK(dqn.gradient_steps_done() == 10);
  dqn.step();  // step 5 020
  CHECK(dqn.gradient_steps_done() == 20);
  CHECK(dqn.buffer().size() == 5020);
  const RunRow row = dqn.take_window();
  CHECK(row.loss > 0);
  CHECK(std::isnan(row.entropy));
  CHECK(std::isnan(row.kl));
}

TEST_CASE("DQN targets: done (terminated or truncated) stops bootstrapping") {
  Eigen::VectorXf rewards(3), dones(3), targets(3);
  rewards << 1, -1, 0.5;
  dones << 0, 1, 0;
  Eigen::MatrixXf next_q(2, 3);
  next_q << 2, 10, -3, 4, 7, -1;  // max per column: 4, 10, -1
  dqn_targets(rewards, dones, next_q, 0.9, targets);
  CHECK(targets[0] == doctest::Approx(1 + 0.9 * 4));
  CHECK(targets[1] == doctest::Approx(-1));  // no bootstrap
  CHECK(targets[2] == doctest::Approx(0.5 + 0.9 * -1));
}

TEST_CASE("DQN stores a truncated and a terminated step both as done, with the final observation") {
  DqnSettings s;
  s.learning_starts = 1'000'000;
  Dqn dqn("CartPole-v1", s, 2);
  dqn.step();
  CHECK(dqn.buffer().done(dqn.buffer().last_index()) == 0.0f);

  // Truncation: the time limit is hit from a safe, centred state.
  const double centred[4] = {0, 0, 0, 0};
  dqn.environment().set_state(centred);
  dqn.environment().set_elapsed_steps(dqn.environment().max_episode_steps() - 1);
  float before[4];
  dqn.environment().observe(before);
  dqn.step();
  int i = dqn.buffer().last_index();
  CHECK(dqn.buffer().done(i) == 1.0f);
  CHECK(dqn.buffer().state(i)(0) == before[0]);
  CHECK(std::abs(dqn.buffer().next_state(i)(1)) > 0.1f);  // the step's own next state (velocity +-0.195), not a reset one
  CHECK(dqn.environment().elapsed_steps() == 0);          // a new episode started

  // Termination: the cart leaves the track.
  const double leaving[4] = {2.39, 5.0, 0, 0};
  dqn.environment().set_state(leaving);
  dqn.step();
  i = dqn.buffer().last_index();
  CHECK(dqn.buffer().done(i) == 1.0f);
  CHECK(dqn.buffer().next_state(i)(0) > 2.4f);
}

TEST_CASE("DQN target network: its own random init, then a soft update of tau 0.005 after every gradient step") {
  Dqn dqn("CartPole-v1", one_transition(), 3);
  const Eigen::VectorXf online0 = dqn.online().parameters(), target0 = dqn.target().parameters();
  CHECK((online0 - target0).cwiseAbs().maxCoeff() > 0.05f);  // not a copy
  for (int l = 0; l < dqn.target().layers(); ++l)
    CHECK(dqn.target().weight(l).cwiseAbs().maxCoeff() <= 1 / std::sqrt(double(dqn.target().sizes()[l])));

  dqn.step();
  // The loss the gradient step must report: (Q(s, a) - y)^2 (mean squared error, no 1/2).
  const auto [q, y] = q_and_target(dqn);

  dqn.gradient_step();
  const RunRow row = dqn.take_window();
  CHECK(row.loss == doctest::Approx((q - y) * (q - y)).epsilon(1e-5));
  const Eigen::VectorXf online1 = dqn.online().parameters();
  CHECK(online1 != online0);
  const Eigen::VectorXf expected = 0.995f * target0 + 0.005f * online1;
  CHECK((dqn.target().parameters() - expected).cwiseAbs().maxCoeff() < 1e-6f);

  // The step moved Q(s, a) towards y (one RMSprop step, about lr per weight).
  CHECK(std::abs(q_and_target(dqn).q - y) < std::abs(q - y));
}

TEST_CASE("DQN loss_last: the TD loss of the window's last gradient step, not their mean nor the first") {
  Dqn dqn("CartPole-v1", one_transition(), 5);
  dqn.step();
  std::vector<double> losses;  // each gradient step's loss, computed here before it
  for (int k = 0; k < 4; ++k) {
    const auto [q, y] = q_and_target(dqn);
    losses.push_back((q - y) * (q - y));
    dqn.gradient_step();
  }
  const RunRow row = dqn.take_window();
  CHECK(row.loss_last == doctest::Approx(losses[3]).epsilon(1e-5));
  CHECK(row.loss == doctest::Approx((losses[0] + losses[1] + losses[2] + losses[3]) / 4).epsilon(1e-5));
  // The three differ by far more than the tolerance: the test tells them apart.
  CHECK(std::abs(losses[3] - row.loss) > 1e-3 * losses[3]);
  CHECK(std::abs(losses[3] - losses[0]) > 1e-3 * losses[3]);
  CHECK(std::isnan(row.entropy_last));
  CHECK(std::isnan(row.kl_last));
  // A window without a gradient step: loss_last is 0, as loss is.
  const RunRow empty = dqn.take_window();
  CHECK(empty.loss == 0);
  CHECK(empty.loss_last == 0);
  CHECK(std::isnan(empty.entropy_last));
}

TEST_CASE("DQN TD loss is the mean squared error (no 1/2) and its gradient matches finite differences") {
  Eigen::MatrixXf q(3, 4), grad(3, 4), scratch(3, 4);
  q << 0.5, -1, 2, 0, 1, 1, -0.5, 3, 0, 2, 1, -1;
  Eigen::VectorXi actions(4);
  actions << 0, 2, 1, 1;
  Eigen::VectorXf y(4);
  y << 1, 0, 2, -2;
  const double loss = dqn_td_loss(q, actions, y, grad);
  // errors: q(0,0) - 1 = -0.5, q(2,1) - 0 = 2, q(1,2) - 2 = -2.5, q(1,3) + 2 = 5
  CHECK(loss == doctest::Approx((0.25 + 4 + 6.25 + 25) / 4));
  double worst = 0;
  for (int i = 0; i < q.size(); ++i) {
    Eigen::MatrixXf up = q, down = q;
    up.data()[i] += 1e-2f;
    down.data()[i] -= 1e-2f;
    const double fd = (dqn_td_loss(up, actions, y, scratch) - dqn_td_loss(down, actions, y, scratch)) / 2e-2;
    worst = std::max(worst, std::abs(fd - grad.data()[i]));
  }
  CHECK(worst < 1e-4);
  CHECK(grad(1, 3) == doctest::Approx(2 * 5 / 4.0));
  CHECK(grad(0, 1) == 0);
}
