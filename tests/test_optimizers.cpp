// Adam and RMSprop against values computed by hand from PyTorch's update formulas.
#include <doctest/doctest.h>

#include <cmath>

#include "optim/adam.hpp"
#include "optim/rmsprop.hpp"

using namespace micarl;

TEST_CASE("two Adam steps follow torch.optim.Adam's formulas") {
  Eigen::VectorXf p(2), g(2);
  p << 1.0f, -2.0f;
  Adam adam(2, {0.1, 0.9, 0.999, 1e-8});
  g << 0.5f, -4.0f;
  adam.step(p, g);
  // t = 1: m = 0.1 g, v = 0.001 g^2, step = lr/0.1 * m / (sqrt(v)/sqrt(0.001) + eps) = lr * sign(g).
  CHECK(p(0) == doctest::Approx(0.9).epsilon(1e-6));
  CHECK(p(1) == doctest::Approx(-1.9).epsilon(1e-6));
  g << -1.0f, 2.0f;
  adam.step(p, g);
  for (int k = 0; k < 2; ++k) {
    const double g1 = k == 0 ? 0.5 : -4.0, g2 = k == 0 ? -1.0 : 2.0;
    const double m = 0.9 * (0.1 * g1) + 0.1 * g2;
    const double v = 0.999 * (0.001 * g1 * g1) + 0.001 * g2 * g2;
    const double expected = (k == 0 ? 0.9 : -1.9) - (0.1 / (1 - 0.81)) * m / (std::sqrt(v) / std::sqrt(1 - 0.999 * 0.999) + 1e-8);
    CHECK(p(k) == doctest::Approx(expected).epsilon(1e-6));
  }
  adam.reset();
  CHECK(adam.steps() == 0);
}

TEST_CASE("two RMSprop steps follow torch.optim.RMSprop's formulas") {
  Eigen::VectorXf p(1), g(1);
  p << 0.5f;
  RMSprop rms(1, {7e-4, 0.99, 1e-8});
  g << 2.0f;
  rms.step(p, g);
  double v = 0.01 * 4.0;
  double expected = 0.5 - 7e-4 * 2.0 / (std::sqrt(v) + 1e-8);
  CHECK(p(0) == doctest::Approx(expected).epsilon(1e-6));
  g << -0.5f;
  rms.step(p, g);
  v = 0.99 * v + 0.01 * 0.25;
  expected -= 7e-4 * -0.5 / (std::sqrt(v) + 1e-8);
  CHECK(p(0) == doctest::Approx(expected).epsilon(1e-6));
}

TEST_CASE("Adam's one-pass update gives the whole-vector formulas' result bit for bit, with the exact square root") {
  const int size = 2500;  // more than one chunk, and a partial one
  Eigen::VectorXf p = Eigen::VectorXf::LinSpaced(size, -1.0f, 1.0f), g(size);
  Eigen::ArrayXf q = p.array(), m = Eigen::ArrayXf::Zero(size), v = Eigen::ArrayXf::Zero(size);
  AdamSettings settings;
  settings.lr = 3e-3;
  Adam adam(size, settings);
  for (int t = 1; t <= 5; ++t) {
    for (int k = 0; k < size; ++k) g(k) = std::sin(0.37f * k + t);
    adam.step(p, g);
    // The same formulas on the whole vector at once, with IEEE sqrt (Eigen's array sqrt is an
    // approximation in its vector lanes).
    const float step_size = static_cast<float>(settings.lr / (1 - std::pow(settings.beta1, t)));
    const float sqrt_bc2 = static_cast<float>(std::sqrt(1 - std::pow(settings.beta2, t)));
    m = 0.9f * m + (1 - 0.9f) * g.array();
    v = 0.999f * v + (1 - 0.999f) * g.array().square();
    q -= step_size * m / (v.unaryExpr([](float x) { return std::sqrt(x); }) / sqrt_bc2 + 1e-8f);
  }
  CHECK((p.array() == q).all());
  CHECK(adam.steps() == 5);
}
