// The trainable part of MicaRL's iteration i (paper Sec. 4, "Implementation details"):
// the new block h_i of n units reading the old features phi_{i-1}(s) (d of them), and the delta
// head over the new features phi_i(s) = [phi_{i-1}(s); h_i(s)]:
//   h_i(s)     = act(W_b phi_{i-1}(s) + b_b)                          (n)
//   delta(s,.) = W_do phi_{i-1}(s) + W_dn h_i(s) + b_d                 (A)
// Old features are inputs only (frozen), so no gradient flows into them.
//
// All trainable parameters live in one flat vector (for Adam), laid out as
//   [ F (d x (n+A)) | b_b (n) | W_dn (A x n) | b_d (A) ],  column-major,
// where F = [W_b; W_do]^T fuses the block's weights and the delta head's old-feature weights:
// one column per new unit, then one column per action. A minibatch is then one product
// X^T F forward and one product X G for the weight gradient (X: the d x B old features).
//
// A template so that the tests can check the analytic gradient in double precision.
#pragma once
#include <Eigen/Core>
#include <cmath>
#include <type_traits>

#include "cascade_q_network.hpp"

namespace micarl {

template <class Scalar>
class DeltaModel {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using RowVector = Eigen::Matrix<Scalar, 1, Eigen::Dynamic>;

  DeltaModel() = default;
  DeltaModel(int old_features, int block_size, int actions, Activation activation)
      : d_(old_features), n_(block_size), a_(actions), activation_(activation) {}

  int old_features() const { return d_; }
  int block_size() const { return n_; }
  int actions() const { return a_; }
  Activation activation() const { return activation_; }
  Eigen::Index parameter_count() const { return Eigen::Index(d_) * (n_ + a_) + n_ + a_ * n_ + a_; }

  // Views of a flat parameter (or gradient) vector.
  template <class P> auto fused(P* p) const { return Eigen::Map<Mat<P>>(p, d_, n_ + a_); }
  template <class P> auto block_weights_t(P* p) const { return fused(p).leftCols(n_); }   // W_b^T (d x n)
  template <class P> auto delta_old_t(P* p) const { return fused(p).rightCols(a_); }      // W_do^T (d x A)
  template <class P> auto block_bias(P* p) const { return Eigen::Map<Vec<P>>(p + off_bb(), n_); }
  template <class P> auto delta_new(P* p) const { return Eigen::Map<Mat<P>>(p + off_wdn(), a_, n_); }  // W_dn
  template <class P> auto delta_bias(P* p) const { return Eigen::Map<Vec<P>>(p + off_bd(), a_); }

  // delta(s, .) for old features X (d x m) into out (A x m); the block's output h_i (n x m) into
  // *hidden if given. One product for the pre-activations of both the block and the head.
  void values(const Scalar* theta, const Eigen::Ref<const Matrix>& x, Eigen::Ref<Matrix> out, Matrix* hidden = nullptr) {
    const Eigen::Index m = x.cols();
    z_.resize(m, n_ + a_);
    z_.noalias() = x.transpose() * fused(theta);                       // (m x (n+A))
    auto h = z_.leftCols(n_);
    h.rowwise() += block_bias(theta).transpose();
    activate(h);                                                       // h_i(s), states on rows
    auto dz = z_.rightCols(a_);
    dz.noalias() += h * delta_new(theta).transpose();
    dz.rowwise() += delta_bias(theta).transpose();
    out = dz.transpose();
    if (hidden) *hidden = h.transpose();
  }

  // Eq. 5 on a minibatch: mean_j (delta(s_j, a_j) - T_j)^2, and its gradient with respect to
  // every trainable parameter into grad (same layout as theta). X is d x B.
  Scalar loss_and_gradient(const Scalar* theta, const Eigen::Ref<const Matrix>& x, const int* actions,
                           const Scalar* targets, Scalar* grad) {
    const Eigen::Index b = x.cols();
    // Forward: one product X^T F gives the block's pre-activations and W_do phi_{i-1}.
    z_.resize(b, n_ + a_);
    z_.noalias() = x.transpose() * fused(theta);
    auto h = z_.leftCols(n_);
    h.rowwise() += block_bias(theta).transpose();
    activate(h);
    auto dz = z_.rightCols(a_);
    dz.noalias() += h * delta_new(theta).transpose();
    dz.rowwise() += delta_bias(theta).transpose();                     // delta(s_j, .) on row j
    // Residuals; dL/ddelta(s_j, a_j) = 2 (delta - T) / B, zero for the other actions.
    g_.setZero(b, n_ + a_);
    auto gd = g_.rightCols(a_);
    Scalar loss = 0;
    for (Eigen::Index j = 0; j < b; ++j) {
      const Scalar r = dz(j, actions[j]) - targets[j];
      loss += r * r;
      gd(j, actions[j]) = 2 * r / Scalar(b);
    }
    loss /= Scalar(b);
    // Head: W_dn and b_d.
    delta_new(grad).noalias() = gd.transpose() * h;
    delta_bias(grad) = gd.colwise().sum().transpose();
    // Block: back through W_dn and the activation (its derivative read from the output h).
    auto gu = g_.leftCols(n_);
    gu.noalias() = gd * delta_new(theta);
    if (activation_ == Activation::tanh)
      gu.array() *= Scalar(1) - h.array().square();
    else
      gu.array() *= (h.array() > Scalar(0)).template cast<Scalar>();
    block_bias(grad) = gu.colwise().sum().transpose();
    // One product X G for the weights of F = [W_b; W_do]^T.
    fused(grad).noalias() = x * g_;
    return loss;
  }

 private:
  template <class P> using Mat = std::conditional_t<std::is_const_v<P>, const Matrix, Matrix>;
  template <class P> using Vec = std::conditional_t<std::is_const_v<P>, const Vector, Vector>;
  Eigen::Index off_bb() const { return Eigen::Index(d_) * (n_ + a_); }
  Eigen::Index off_wdn() const { return off_bb() + n_; }
  Eigen::Index off_bd() const { return off_wdn() + Eigen::Index(a_) * n_; }

  template <class Block>
  void activate(Block&& u) const {
    if (activation_ == Activation::tanh)
      u.array() = u.array().tanh();
    else
      u.array() = u.array().max(Scalar(0));
  }

  int d_ = 0, n_ = 0, a_ = 0;
  Activation activation_ = Activation::tanh;
  Matrix z_, g_;  // workspaces: (B x (n+A)) pre-activations / outputs, gradients
};

}  // namespace micarl
