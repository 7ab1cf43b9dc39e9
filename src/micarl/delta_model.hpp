// The trainable part of MicaRL's iteration i (paper Sec. 3, "Implementation details"):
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
// X^T F forward and one product X G for the weight gradient (X: the d x B old features), by the
// kernels of micarl_kernels.hpp on the states' columns in place (narrow F) or by Eigen.
//
// With a fan-in (BlockInputs: the block reads rows [0, head) and [recent_first, recent_first +
// recent) of X only, d_b = head + recent of them), W_b^T is d_b x n and the layout is
//   [ W_b^T (d_b x n) | W_do^T (d x A) | b_b (n) | W_dn (A x n) | b_d (A) ],
// which for d_b = d is F's: the block's products read its two ranges in place (or, with the
// AVX-512 kernels, the same rows gathered: BlockColumns), the head's all d.
//
// A template so that the tests can check the analytic gradient in double precision.
#pragma once
#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "optim/adam.hpp"
#include "micarl/bf16.hpp"
#include "micarl/cascade_q_network.hpp"
#include "micarl/micarl_kernels.hpp"

namespace micarl {

// The rows of the old features X that the new block reads: [0, head) and [recent_first,
// recent_first + recent). all(d): every row, the paper's cascade.
struct BlockInputs {
  int head = 0, recent_first = 0, recent = 0;
  static BlockInputs all(int d) { return {d, d, 0}; }
  int size() const { return head + recent; }
};

template <class Scalar>
class DeltaModel {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using RowVector = Eigen::Matrix<Scalar, 1, Eigen::Dynamic>;

  DeltaModel() = default;
  DeltaModel(int old_features, int block_size, int actions, Activation activation)
      : DeltaModel(old_features, block_size, actions, activation, BlockInputs::all(old_features)) {}
  DeltaModel(int old_features, int block_size, int actions, Activation activation, BlockInputs inputs)
      : d_(old_features), n_(block_size), a_(actions), activation_(activation), in_(inputs), db_(inputs.size()) {
    if (in_.head < 0 || in_.recent < 0 || db_ > d_ || (in_.recent > 0 && (in_.recent_first < in_.head || in_.recent_first + in_.recent > d_)))
      throw std::invalid_argument("DeltaModel: the block's input rows must lie within the old features");
    if (db_ == d_ && in_.head != d_) throw std::invalid_argument("DeltaModel: a block reading every row is BlockInputs::all");
  }

  int old_features() const { return d_; }
  const BlockInputs& block_inputs() const { return in_; }
  int block_input_size() const { return db_; }
  // The block reads every row of X: F is one d x (n+A) matrix (the paper's cascade).
  bool reads_all() const { return db_ == d_; }
  int block_size() const { return n_; }
  int actions() const { return a_; }
  Activation activation() const { return activation_; }
  Eigen::Index parameter_count() const { return off_bb() + n_ + a_ * n_ + a_; }

  // Views of a flat parameter (or gradient) vector.
  template <class P> auto fused(P* p) const {  // F (d x (n+A)), when the block reads every row
    if (!reads_all()) throw std::logic_error("DeltaModel::fused: a fan-in block's weights are not fused with the head's");
    return Eigen::Map<Mat<P>>(p, d_, n_ + a_);
  }
  template <class P> auto block_weights_t(P* p) const { return Eigen::Map<Mat<P>>(p, db_, n_); }      // W_b^T (d_b x n)
  template <class P> auto delta_old_t(P* p) const { return Eigen::Map<Mat<P>>(p + off_do(), d_, a_); }  // W_do^T (d x A)
  template <class P> auto block_bias(P* p) const { return Eigen::Map<Vec<P>>(p + off_bb(), n_); }
  template <class P> auto delta_new(P* p) const { return Eigen::Map<Mat<P>>(p + off_wdn(), a_, n_); }  // W_dn
  template <class P> auto delta_bias(P* p) const { return Eigen::Map<Vec<P>>(p + off_bd(), a_); }

  // delta(s, .) for old features X (d x m) into out (A x m); the block's output h_i (n x m) into
  // *hidden if given. One product for the pre-activations of both the block and the head.
  void values(const Scalar* theta, const Eigen::Ref<const Matrix>& x, Eigen::Ref<Matrix> out, Matrix* hidden = nullptr) {
    const Eigen::Index m = x.cols();
    if (in_place()) {
      columns_.resize(m);
      for (Eigen::Index c = 0; c < m; ++c) columns_[c] = x.data() + c * x.outerStride();
      forward_products(theta, columns_.data(), static_cast<int>(m), nullptr);
    } else {
      forward_products(theta, x);
    }
    forward_heads(theta);
    out = z_.rightCols(a_).transpose();
    if (hidden) *hidden = z_.leftCols(n_).transpose();
  }
  // The same on the columns x[0..m) in place (in_place() only); xb: see BlockColumns.
  void values(const Scalar* theta, const Scalar* const* x, int m, Eigen::Ref<Matrix> out, const Scalar* const* xb = nullptr) {
    if (!in_place()) throw std::logic_error("DeltaModel::values: these products do not read the columns in place");
    forward_products(theta, x, m, xb);
    forward_heads(theta);
    out = z_.rightCols(a_).transpose();
  }

  // Eq. 4 on a minibatch: mean_j (delta(s_j, a_j) - T_j)^2, and its gradient with respect to
  // every trainable parameter into grad (same layout as theta). The states' old features are
  // the columns x[0..b) (d values each).
  Scalar loss_and_gradient(const Scalar* theta, const Scalar* const* x, int b, const int* actions,
                           const Scalar* targets, Scalar* grad) {
    const Scalar loss = forward_and_head_gradient(theta, x, b, actions, targets, grad, nullptr);
    // One product X G for the weights of F = [W_b; W_do]^T (a fan-in block: one per input range
    // for W_b, one over every row for W_do).
    if (use_kernels() && reads_all()) {
      kernels::outer_products<Scalar>(d_, b, x, n_ + a_, g_.data(), b, grad, d_);
    } else if (in_place()) {
      kernels::outer_products<Scalar>(in_.head, b, x, n_, g_.data(), b, grad, db_);
      if (in_.recent > 0)
        kernels::outer_products<Scalar>(in_.recent, b, shifted(x, b), n_, g_.data(), b, grad + in_.head, db_);
      kernels::outer_products<Scalar>(d_, b, x, a_, g_.data() + Eigen::Index(n_) * b, b, grad + off_do(), d_);
    } else if (reads_all()) {
      fused(grad).noalias() = x_ * g_;
    } else {
      block_weights_t(grad).topRows(in_.head).noalias() = x_.topRows(in_.head) * g_.leftCols(n_);
      block_weights_t(grad).bottomRows(in_.recent).noalias() = x_.middleRows(in_.recent_first, in_.recent) * g_.leftCols(n_);
      delta_old_t(grad).noalias() = x_ * g_.rightCols(a_);
    }
    return loss;
  }

  // One SGD step of Alg. 1's inner loop: the loss and gradient above, then Adam's step on theta.
  // With the AVX-512 kernels the gradient of F (all but a few hundred of the parameters) goes
  // straight from the product's registers into Adam's update, never through memory; the result
  // is the same bit for bit as loss_and_gradient followed by adam.step (tests/test_kernels.cpp).
  // xb: the block's input rows of the same states, gathered (BlockColumns), or null.
  Scalar train_step(Scalar* theta, const Scalar* const* x, int b, const int* actions, const Scalar* targets,
                    Scalar* grad, Adam& adam, const Scalar* const* xb = nullptr) {
#ifdef MICARL_AVX512_KERNELS
    if constexpr (std::is_same_v<Scalar, float>) {
      const Scalar loss = forward_and_head_gradient(theta, x, b, actions, targets, grad, xb);
      const AdamStep step = adam.begin_step();
      float* const m = adam.first_moment_data();
      float* const v = adam.second_moment_data();
      if (reads_all()) {
        kernels::outer_products_adam(d_, b, x, n_ + a_, g_.data(), b, step, theta, m, v, d_);
        adam.update(step, theta, grad, off_bb(), parameter_count() - off_bb());
      } else {  // a fan-in block: its gradient into grad, the head's rows fused, then Adam on the rest
        block_gradient(x, xb, b, grad);
        const Eigen::Index o = off_do();
        kernels::outer_products_adam(d_, b, x, a_, g_.data() + Eigen::Index(n_) * b, b, step, theta + o, m + o, v + o, d_);
        adam.update(step, theta, grad, 0, o);
        adam.update(step, theta, grad, off_bb(), parameter_count() - off_bb());
      }
      return loss;
    }
#endif
    const Scalar loss = loss_and_gradient(theta, x, b, actions, targets, grad);
    Eigen::Map<Vector> p(theta, parameter_count());
    adam.step(p, Eigen::Map<const Vector>(grad, parameter_count()));
    return loss;
  }

  // The same for the columns of a matrix (d x B).
  Scalar loss_and_gradient(const Scalar* theta, const Eigen::Ref<const Matrix>& x, const int* actions,
                           const Scalar* targets, Scalar* grad) {
    columns_.resize(x.cols());
    for (Eigen::Index c = 0; c < x.cols(); ++c) columns_[c] = x.data() + c * x.outerStride();
    return loss_and_gradient(theta, columns_.data(), static_cast<int>(x.cols()), actions, targets, grad);
  }

  // --- --precision bf16 (float only): the products read bf16 columns of the old features
  // (rows padded with zeros to a multiple of 32) and the weights over them rounded to bf16
  // (f_bf16_, same padding), accumulating in float; theta, the heads and Adam stay float.
  // The full cascade: F, every product. A fan-in block: the delta head's W_do over every feature
  // (the products that stream the whole store); the block's own d_b rows stay float, read from
  // the float columns x (its products are the fp32 path's). ---
  Eigen::Index rows_bf16() const { return (Eigen::Index(d_) + 31) / 32 * 32; }
  // The weight columns that are rounded: F's n + A, or W_do's A.
  int columns_bf16() const { return reads_all() ? n_ + a_ : a_; }
  // f_bf16_ <- bf16(F) or bf16(W_do^T) (after theta was set other than by train_step_bf16).
  void round_weights(const Scalar* theta) {
    const Eigen::Index rows = rows_bf16();
    const Scalar* first = reads_all() ? theta : theta + off_do();
    f_bf16_.assign(static_cast<std::size_t>(rows) * columns_bf16(), 0);
    for (int j = 0; j < columns_bf16(); ++j) to_bf16(first + Eigen::Index(j) * d_, f_bf16_.data() + j * rows, d_);
  }
  // delta(s, .) (A x m) of the states x[0..m) (their float columns x, bf16 columns xh).
  void values_bf16(const Scalar* theta, const Scalar* const* x, const bf16* const* xh, int m, Eigen::Ref<Matrix> out,
                   const Scalar* const* xb = nullptr) {
    static_assert(std::is_same_v<Scalar, float>, "bf16 products are float");
#ifdef MICARL_BF16_KERNELS
    forward_products_bf16(theta, x, xh, m, xb);
    forward_heads(theta);
    out = z_.rightCols(a_).transpose();
#else
    throw std::logic_error("this binary has no bf16 kernels");
#endif
  }
  // train_step with bf16 products; f_bf16_ follows theta.
  Scalar train_step_bf16(Scalar* theta, const Scalar* const* x, const bf16* const* xh, int b, const int* actions,
                         const Scalar* targets, Scalar* grad, Adam& adam, const Scalar* const* xb = nullptr) {
    static_assert(std::is_same_v<Scalar, float>, "bf16 products are float");
#ifdef MICARL_BF16_KERNELS
    forward_products_bf16(theta, x, xh, b, xb);
    const Scalar loss = head_gradient(theta, b, actions, targets, grad);
    const AdamStep step = adam.begin_step();
    float* const m = adam.first_moment_data();
    float* const v = adam.second_moment_data();
    if (reads_all()) {
      kernels::outer_products_adam_bf16(d_, b, xh, n_ + a_, g_.data(), b, step, theta, m, v, d_, f_bf16_.data(), rows_bf16());
      adam.update(step, theta, grad, off_bb(), parameter_count() - off_bb());
    } else {  // the block's gradient in float, as train_step; the head's rows in bf16
      block_gradient(x, xb, b, grad);
      const Eigen::Index o = off_do();
      kernels::outer_products_adam_bf16(d_, b, xh, a_, g_.data() + Eigen::Index(n_) * b, b, step, theta + o, m + o,
                                        v + o, d_, f_bf16_.data(), rows_bf16());
      adam.update(step, theta, grad, 0, o);
      adam.update(step, theta, grad, off_bb(), parameter_count() - off_bb());
    }
    return loss;
#else
    throw std::logic_error("this binary has no bf16 kernels");
#endif
  }

  // Below this many trainable columns (n + A) the portable products use the kernels of
  // micarl_kernels.hpp; above, Eigen's general product (which is then the faster one). The
  // AVX-512 kernels are used for every width.
  static constexpr int kNarrow = 24;
  bool narrow() const { return n_ + a_ < kNarrow; }
  bool use_kernels() const { return narrow() || (std::is_same_v<Scalar, float> && kernels::kHandKernels); }
  // The kernels read the states' columns in place: the full cascade where use_kernels() says so;
  // a fan-in block always (its delta head's product has only A columns, each the length of the
  // whole store, which Eigen's general product would first gather and pack).
  bool in_place() const { return use_kernels() || !reads_all(); }

 private:
  template <class P> using Mat = std::conditional_t<std::is_const_v<P>, const Matrix, Matrix>;
  template <class P> using Vec = std::conditional_t<std::is_const_v<P>, const Vector, Vector>;
  Eigen::Index off_do() const { return Eigen::Index(db_) * n_; }
  Eigen::Index off_bb() const { return off_do() + Eigen::Index(d_) * a_; }
  Eigen::Index off_wdn() const { return off_bb() + n_; }
  Eigen::Index off_bd() const { return off_wdn() + Eigen::Index(a_) * n_; }

  // The forward pass on a minibatch and the backward pass down to G = dL/dZ (g_, B x (n+A)):
  // the loss, and the gradients of b_b, W_dn and b_d into grad. F's gradient is X G.
  Scalar forward_and_head_gradient(const Scalar* theta, const Scalar* const* x, int b, const int* actions,
                                   const Scalar* targets, Scalar* grad, const Scalar* const* xb) {
    // Forward: one product X^T F gives the block's pre-activations and W_do phi_{i-1}.
    if (in_place()) {
      forward_products(theta, x, b, xb);
    } else {
      x_.resize(d_, b);
      for (int j = 0; j < b; ++j) x_.col(j) = Eigen::Map<const Vector>(x[j], d_);
      forward_products(theta, x_);
    }
    return head_gradient(theta, b, actions, targets, grad);
  }

  // z_ (m x (n+A)) = X^T F by the kernels, on the columns x[0..m) in place (prefetching them).
  void forward_products(const Scalar* theta, const Scalar* const* x, int m, const Scalar* const* xb) {
    z_.resize(m, n_ + a_);
    if (reads_all()) {
      kernels::dot_products<Scalar>(d_, m, x, n_ + a_, theta, d_, z_.data(), 1, m, true);
      return;
    }
    // A fan-in block: its own rows, then the head over every row.
    block_products(theta, x, xb, m);
    kernels::dot_products<Scalar>(d_, m, x, a_, theta + off_do(), d_, z_.data() + Eigen::Index(n_) * m, 1, m, true);
  }
  // A fan-in block's pre-activations into z_'s first n columns: its input rows, plus its recent
  // rows (read at their offset).
  void block_products(const Scalar* theta, const Scalar* const* x, const Scalar* const* xb, int m) {
#ifdef MICARL_AVX512_KERNELS
    if constexpr (std::is_same_v<Scalar, float>) {
      // The units along the lanes (kernels::unit_products): W_b row after row, the states' sums
      // per unit contiguous, then into z_'s first n columns.
      const Eigen::Index ldw = (n_ + 15) / 16 * 16;
      rows_.setZero(ldw, db_);
      rows_.topRows(n_) = block_weights_t(theta).transpose();
      units_.resize(ldw, m);
      const BlockColumns c = block_columns(x, xb);
      kernels::unit_products(c.head, c.first, c.recent, m, c.x, n_, rows_.data(), ldw, units_.data(), ldw, 1);
      z_.leftCols(n_) = units_.topRows(n_).transpose();
      return;
    }
#endif
    kernels::dot_products<Scalar>(in_.head, m, x, n_, theta, db_, z_.data(), 1, m, true);
    if (in_.recent > 0) {
      recent_.resize(m, n_);
      kernels::dot_products<Scalar>(in_.recent, m, shifted(x, m), n_, theta + in_.head, db_, recent_.data(), 1, m);
      z_.leftCols(n_) += recent_;
    }
  }
#ifdef MICARL_AVX512_KERNELS
  // A fan-in block's weight gradient W_b^T (d_b x n) into grad's first d_b n places, from G's first n
  // columns: the units along the lanes (kernels::unit_outer_products), the same sums as
  // loss_and_gradient's outer_products over the two ranges.
  void block_gradient(const Scalar* const* x, const Scalar* const* xb, int b, Scalar* grad) {
    const Eigen::Index ldg = (n_ + 15) / 16 * 16;
    units_.setZero(ldg, b);
    units_.topRows(n_) = g_.leftCols(n_).transpose();  // state after state
    const BlockColumns c = block_columns(x, xb);
    kernels::unit_outer_products(c.head, c.first, c.recent, b, c.x, n_, units_.data(), ldg, grad, db_);
  }
  // Where the unit kernels read a fan-in block's inputs: the states' columns x (rows [0, head) and
  // [recent_first, recent_first + recent)), or the same rows gathered, d_b of them in a row, in xb.
  // Each of the kernels' sums runs over the same values in the same order either way.
  struct BlockColumns {
    const Scalar* const* x;
    Eigen::Index head, first, recent;
  };
  BlockColumns block_columns(const Scalar* const* x, const Scalar* const* xb) const {
    return xb ? BlockColumns{xb, db_, db_, 0} : BlockColumns{x, in_.head, in_.recent_first, in_.recent};
  }
#endif
#ifdef MICARL_BF16_KERNELS
  // z_ (m x (n+A)) with bf16 products: X^T F on the bf16 columns (the full cascade), or a fan-in
  // block's rows on the float columns and the delta head's on the bf16 ones.
  void forward_products_bf16(const Scalar* theta, const Scalar* const* x, const bf16* const* xh, int m,
                             const Scalar* const* xb) {
    z_.resize(m, n_ + a_);
    if (reads_all()) {
      kernels::dot_products_bf16(d_, m, xh, n_ + a_, f_bf16_.data(), rows_bf16(), z_.data(), 1, m);
      return;
    }
    block_products(theta, x, xb, m);
    kernels::dot_products_bf16(d_, m, xh, a_, f_bf16_.data(), rows_bf16(), z_.data() + Eigen::Index(n_) * m, 1, m);
  }
#endif
  // The same by Eigen's products, for the columns of a matrix (d x m).
  void forward_products(const Scalar* theta, const Eigen::Ref<const Matrix>& x) {
    zt_.resize(n_ + a_, x.cols());
    if (reads_all()) {
      zt_.noalias() = fused(theta).transpose() * x;
    } else {
      auto w = block_weights_t(theta);
      zt_.topRows(n_).noalias() = w.topRows(in_.head).transpose() * x.topRows(in_.head);
      zt_.topRows(n_).noalias() += w.bottomRows(in_.recent).transpose() * x.middleRows(in_.recent_first, in_.recent);
      zt_.bottomRows(a_).noalias() = delta_old_t(theta).transpose() * x;
    }
    z_ = zt_.transpose();
  }

  // The columns x[0..m) moved to the block's recent rows.
  const Scalar* const* shifted(const Scalar* const* x, int m) {
    shifted_.resize(m);
    for (int j = 0; j < m; ++j) shifted_[j] = x[j] + in_.recent_first;
    return shifted_.data();
  }

  // From z_ = X^T F of a minibatch: the heads, the loss and its gradient down to g_.
  Scalar head_gradient(const Scalar* theta, int b, const int* actions, const Scalar* targets, Scalar* grad) {
    forward_heads(theta);
    auto h = z_.leftCols(n_);
    auto dz = z_.rightCols(a_);                                        // delta(s_j, .) on row j
    // Residuals; dL/ddelta(s_j, a_j) = 2 (delta - T) / B, zero for the other actions.
    g_.setZero(b, n_ + a_);
    auto gd = g_.rightCols(a_);
    Scalar loss = 0;
    for (int j = 0; j < b; ++j) {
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
    return loss;
  }

  // From z_ = X^T F (m x (n+A)): z_'s first n columns become h_i = act(. + b_b), its last A
  // columns delta = . + h_i W_dn^T + b_d.
  void forward_heads(const Scalar* theta) {
    auto h = z_.leftCols(n_);
    h.rowwise() += block_bias(theta).transpose();
    activate(h);                                                       // h_i(s), states on rows
    auto dz = z_.rightCols(a_);
    dz.noalias() += h * delta_new(theta).transpose();
    dz.rowwise() += delta_bias(theta).transpose();
  }

  template <class Block>
  void activate(Block&& u) const {
    if (activation_ == Activation::tanh)
      u.array() = u.array().tanh();
    else
      u.array() = u.array().max(Scalar(0));
  }

  int d_ = 0, n_ = 0, a_ = 0;
  Activation activation_ = Activation::tanh;
  BlockInputs in_;
  int db_ = 0;  // rows the block reads
  Matrix z_, zt_, g_, x_, recent_, rows_, units_;  // workspaces: pre-activations / outputs (B x (n+A)), gradients, gathered X
  std::vector<const Scalar*> columns_, shifted_;
  std::vector<bf16> f_bf16_;  // F (a fan-in block: W_do^T) rounded to bf16 (--precision bf16)
};

}  // namespace micarl
