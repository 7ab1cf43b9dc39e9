// The baselines' MLP: gradients against central finite differences, PyTorch's initialisation,
// and the soft target update.
#include <doctest/doctest.h>

#include <cmath>

#include "baselines/mlp.hpp"

using namespace micarl;

namespace {

// A loss with a non-trivial gradient: sum_ij c_ij out_ij + 0.5 sum_ij out_ij^2, in double.
double loss_of(const Mlp& net, const Eigen::MatrixXf& x, const Eigen::MatrixXd& c, MlpWorkspace& ws) {
  net.forward(x, ws);
  const Eigen::MatrixXd out = ws.output().cast<double>();
  return (c.array() * out.array()).sum() + 0.5 * out.squaredNorm();
}

// Which hidden units are active: a finite difference that crosses a ReLU kink is not a derivative.
std::vector<bool> pattern(const MlpWorkspace& ws) {
  std::vector<bool> p;
  for (std::size_t l = 1; l + 1 < ws.activation.size(); ++l)
    for (Eigen::Index k = 0; k < ws.activation[l].leftCols(ws.batch).size(); ++k)
      p.push_back(ws.activation[l].leftCols(ws.batch).reshaped()(k) > 0);
  return p;
}

}  // namespace

TEST_CASE("MLP backward matches central finite differences of every parameter") {
  Rng rng(7);
  Mlp net({3, 6, 5, 2}, rng);
  const int m = 4;
  Eigen::MatrixXf x(3, m);
  for (int k = 0; k < x.size(); ++k) x.data()[k] = static_cast<float>(rng.uniform(-2, 2));
  Eigen::MatrixXd c(2, m);
  for (int k = 0; k < c.size(); ++k) c.data()[k] = rng.uniform(-1, 1);

  MlpWorkspace ws, probe;
  loss_of(net, x, c, ws);
  const auto base_pattern = pattern(ws);
  // dLoss/dOut = c + out
  const Eigen::MatrixXf out_grad = (c + ws.output().cast<double>()).cast<float>();
  Eigen::VectorXf grad(net.parameter_count());
  net.backward(out_grad, ws, grad);

  const float h = 1e-2f;  // the loss is piecewise quadratic in each parameter: central differences are exact off kinks
  int compared = 0, nonzero = 0;
  double worst = 0;
  for (Eigen::Index p = 0; p < net.parameter_count(); ++p) {
    const float saved = net.parameters()[p];
    net.parameters()[p] = saved + h;
    const double up = loss_of(net, x, c, probe);
    const bool same_up = pattern(probe) == base_pattern;
    net.parameters()[p] = saved - h;
    const double down = loss_of(net, x, c, probe);
    const bool same_down = pattern(probe) == base_pattern;
    const double step = (static_cast<double>(saved + h) - static_cast<double>(saved - h));
    net.parameters()[p] = saved;
    if (!same_up || !same_down) continue;
    const double fd = (up - down) / step;
    worst = std::max(worst, std::abs(fd - grad[p]) / std::max(1.0, std::abs(fd)));
    ++compared;
    if (std::abs(fd) > 1e-3) ++nonzero;
  }
  CHECK(compared >= net.parameter_count() * 9 / 10);
  CHECK(nonzero >= compared / 2);  // the check is not vacuous
  CHECK(worst < 2e-4);
}

TEST_CASE("MLP layout: layer views cover the flat vector; ReLU hidden layers, linear output") {
  Rng rng(1);
  Mlp net({2, 3, 2}, rng);
  CHECK(net.parameter_count() == 2 * 3 + 3 + 3 * 2 + 2);
  CHECK(net.hidden_units() == 3);
  net.weight(0) << 1, 0, 0, 1, 1, -1;  // rows: h0 = x0, h1 = x1, h2 = x0 - x1
  net.bias(0) << 0, 0, -10;            // h2 is always inactive for small inputs
  net.weight(1) << 1, 2, 100, -1, -1, 100;
  net.bias(1) << 0.5, -0.5;
  Eigen::MatrixXf x(2, 2);
  x << 1, -1, 2, 3;  // columns (1, 2) and (-1, 3)
  MlpWorkspace ws;
  net.forward(x, ws);
  // column 0: h = (1, 2, 0) -> out = (1 + 4 + 0.5, -1 - 2 - 0.5); column 1: h = (0, 3, 0)
  CHECK(ws.output()(0, 0) == doctest::Approx(5.5));
  CHECK(ws.output()(1, 0) == doctest::Approx(-3.5));
  CHECK(ws.output()(0, 1) == doctest::Approx(6.5));
  CHECK(ws.output()(1, 1) == doctest::Approx(-3.5));
  // A smaller batch on the same workspace reuses its buffers.
  net.forward(x.col(1), ws);
  CHECK(ws.output().cols() == 1);
  CHECK(ws.output()(0, 0) == doctest::Approx(6.5));
}

TEST_CASE("MLP initialisation is PyTorch's: weights and biases uniform in +-1/sqrt(fan_in)") {
  Rng rng(3);
  Mlp net({4, 64, 64, 2}, rng);
  for (int l = 0; l < net.layers(); ++l) {
    const double bound = 1 / std::sqrt(static_cast<double>(net.sizes()[l]));
    const auto w = net.weight(l);
    const auto b = net.bias(l);
    CHECK(w.cwiseAbs().maxCoeff() <= bound);
    CHECK(b.cwiseAbs().maxCoeff() <= bound);
    CHECK(w.cwiseAbs().maxCoeff() > 0.9 * bound);  // the whole range is used
    // Uniform in +-bound: mean 0, variance bound^2 / 3.
    const double mean = w.cast<double>().mean();
    const double var = (w.cast<double>().array() - mean).square().mean();
    CHECK(std::abs(mean) < 0.1 * bound);
    CHECK(var == doctest::Approx(bound * bound / 3).epsilon(0.15));
  }
  Mlp other({4, 64, 64, 2}, rng);
  CHECK((other.parameters() - net.parameters()).cwiseAbs().maxCoeff() > 0.1f);
}

TEST_CASE("soft update moves the target by tau towards the source") {
  Rng rng(5);
  Mlp target({2, 4, 1}, rng), source({2, 4, 1}, rng);
  const Eigen::VectorXf before = target.parameters();
  soft_update(target, source, 0.005);
  const Eigen::VectorXf expected = 0.995f * before + 0.005f * source.parameters();
  CHECK((target.parameters() - expected).cwiseAbs().maxCoeff() < 1e-7f);
  CHECK((target.parameters() - before).cwiseAbs().maxCoeff() > 1e-5f);
}
