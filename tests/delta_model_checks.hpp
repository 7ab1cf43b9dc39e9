// Checks of a DeltaModel's loss and gradient that more than one test makes (the full cascade's in
// test_micarl.cpp, the fixed fan-in's in test_fan_in.cpp).
#pragma once
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "micarl/delta_model.hpp"

namespace micarl::testing {

// The largest relative difference, over every parameter, between GRAD (the model's gradient at
// THETA) and the central finite difference of its loss with step H.
inline double worst_gradient_error(DeltaModel<double>& model, const Eigen::VectorXd& theta, const Eigen::MatrixXd& x,
                                   const std::vector<int>& a, const std::vector<double>& t, const Eigen::VectorXd& grad,
                                   double h = 1e-6) {
  Eigen::VectorXd scratch(theta.size());
  double worst = 0;
  for (Eigen::Index p = 0; p < theta.size(); ++p) {
    Eigen::VectorXd plus = theta, minus = theta;
    plus[p] += h, minus[p] -= h;
    const double numeric = (model.loss_and_gradient(plus.data(), x, a.data(), t.data(), scratch.data()) -
                            model.loss_and_gradient(minus.data(), x, a.data(), t.data(), scratch.data())) / (2 * h);
    worst = std::max(worst, std::abs(numeric - grad[p]) / (1e-6 + std::abs(numeric)));
  }
  return worst;
}

// The float instance that training uses is the same code as the double one: at the same
// parameters and batch its loss and gradient agree with LOSS and GRAD to float accuracy.
inline void check_float_agrees(DeltaModel<float>& model_f, const Eigen::VectorXd& theta, const Eigen::MatrixXd& x,
                               const std::vector<int>& a, const std::vector<double>& t, double loss, const Eigen::VectorXd& grad) {
  const Eigen::VectorXf theta_f = theta.cast<float>();
  const Eigen::MatrixXf x_f = x.cast<float>();
  const std::vector<float> t_f(t.begin(), t.end());
  Eigen::VectorXf grad_f(theta.size());
  const float loss_f = model_f.loss_and_gradient(theta_f.data(), x_f, a.data(), t_f.data(), grad_f.data());
  CHECK(std::abs(loss_f - loss) < 1e-5 * (1 + loss));
  CHECK((grad_f.cast<double>() - grad).cwiseAbs().maxCoeff() < 1e-5 * (1 + grad.cwiseAbs().maxCoeff()));
}

}  // namespace micarl::testing
