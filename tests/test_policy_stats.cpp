// Entropy and KL of softmax policies against explicit sums.
#include <doctest/doctest.h>

#include <cmath>

#include "common/policy_stats.hpp"

using namespace micarl;

TEST_CASE("normalised entropy is 1 for uniform, near 0 for a peaked policy, and KL is the explicit sum") {
  Eigen::MatrixXf logits(3, 2), lp(3, 2);
  logits << 0, 30, 0, 0, 0, -30;
  log_softmax_columns(logits, lp);
  CHECK(lp.col(0).array().exp().sum() == doctest::Approx(1.0));
  CHECK(lp(0, 0) == doctest::Approx(-std::log(3.0)));
  Eigen::MatrixXf uniform = lp.col(0).replicate(1, 1);
  CHECK(mean_normalized_entropy(uniform) == doctest::Approx(1.0));
  CHECK(mean_normalized_entropy(lp.col(1)) < 1e-6);

  Eigen::MatrixXf a(3, 1), b(3, 1), la(3, 1), lb(3, 1);
  a << 1.0f, 2.0f, 0.5f;
  b << 0.0f, -1.0f, 1.5f;
  log_softmax_columns(a, la);
  log_softmax_columns(b, lb);
  double expected = 0;
  for (int k = 0; k < 3; ++k) expected += std::exp(la(k)) * (la(k) - lb(k));
  CHECK(mean_kl(la, lb) == doctest::Approx(expected));
  CHECK(mean_kl(la, la) == doctest::Approx(0.0));
  CHECK(mean_kl(la, lb) > 0.1);
}
