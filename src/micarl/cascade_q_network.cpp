#include "micarl/cascade_q_network.hpp"

#include <stdexcept>

#include "micarl/micarl_kernels.hpp"

namespace micarl {

Activation parse_activation(const std::string& name) {
  if (name == "tanh") return Activation::tanh;
  if (name == "relu") return Activation::relu;
  throw std::invalid_argument("unknown activation '" + name + "' (known: tanh relu)");
}

const char* activation_name(Activation a) { return a == Activation::tanh ? "tanh" : "relu"; }

CascadeQNetwork::CascadeQNetwork(int input_size, int action_count, int block_size, Activation activation, int fan_in)
    : input_size_(input_size), action_count_(action_count), block_size_(block_size), activation_(activation), fan_in_(fan_in) {
  if (input_size < 1 || action_count < 1 || block_size < 1)
    throw std::invalid_argument("a cascade network needs positive input, action and block sizes");
  if (fan_in < 0 && fan_in != kAllUnits) throw std::invalid_argument("a cascade network's fan-in is a number of units, or all");
  // Q_0 = 0 and the empty sum: both heads start at zero.
  q_weights_.setZero(action_count, input_size);
  sum_weights_.setZero(action_count, input_size);
  q_bias_.setZero(action_count);
  sum_bias_.setZero(action_count);
}

void CascadeQNetwork::activate(Activation a, Eigen::Ref<Eigen::MatrixXf> u) {
  if (a == Activation::tanh)
    u.array() = u.array().tanh();
  else
    u.array() = u.array().max(0.0f);
}

void CascadeQNetwork::complete_features(Eigen::Ref<Eigen::MatrixXf> features) const {
  complete_features(features, 0);
}

void CascadeQNetwork::complete_features(Eigen::Ref<Eigen::MatrixXf> features, int first_block) const {
  const Eigen::Index m = features.cols();
  if (features.rows() < feature_size()) throw std::invalid_argument("complete_features: too few rows");
  if (!kernels::kHandKernels && block_size_ < 24 && m > kSmallBatch && m % kSmallBatch != 0) {
    // Whole multiples of kSmallBatch through the matrix product, the rest through the kernels
    // (which read every weight once more: worth it while the blocks are narrow).
    const Eigen::Index bulk = m / kSmallBatch * kSmallBatch;
    complete_features(features.leftCols(bulk), first_block);
    complete_features(features.rightCols(m - bulk), first_block);
    return;
  }
  if (kernels::kHandKernels || m < kSmallBatch) {
    // Dot products on the columns in place: with the AVX-512 kernels for any number of states
    // (one pass over each block's weights for all of them), else for a few states (one
    // environment, evaluation episodes).
    columns_.resize(m);
    for (Eigen::Index c = 0; c < m; ++c) columns_[c] = features.col(c).data();
    for (int k = first_block; k < blocks(); ++k) {
      // Block k's rows start where its inputs end: row = input + k n.
      const int d = block_input_size(k), row = input_size_ + k * block_size_, first = block_recent_first(k);
      const float* w = block_weights_t_[k].data();
      if (first == input_size_) {  // one range, rows [0, d): every earlier unit
        kernels::dot_products<float>(d, static_cast<int>(m), columns_.data(), block_size_, w, d,
                                     features.data() + row, features.outerStride(), 1);
      } else {  // the input rows, then the recent units' rows [first, row), read in place
#ifdef MICARL_AVX512_KERNELS
        // The units along the lanes (block_weights_rows_): a few dozen rows per unit are too few
        // for dot products, whose sums end in a reduction across the lanes.
        // The bias and the activation are applied in the kernel, on its registers.
        const Eigen::MatrixXf& wr = block_weights_rows_[k];
        kernels::unit_products(input_size_, first, d - input_size_, static_cast<int>(m), columns_.data(), block_size_,
                               wr.data(), wr.rows(), features.data() + row, features.outerStride(), 1,
                               block_bias_[k].data(),
                               activation_ == Activation::tanh ? kernels::UnitActivation::tanh : kernels::UnitActivation::relu);
        continue;
#else
        kernels::dot_products<float>(input_size_, static_cast<int>(m), columns_.data(), block_size_, w, d,
                                     features.data() + row, features.outerStride(), 1);
        recent_columns_.resize(m);
        for (Eigen::Index c = 0; c < m; ++c) recent_columns_[c] = columns_[c] + first;
        recent_.resize(block_size_, m);
        kernels::dot_products<float>(d - input_size_, static_cast<int>(m), recent_columns_.data(), block_size_,
                                     w + input_size_, d, recent_.data(), block_size_, 1);
        features.middleRows(row, block_size_) += recent_;
#endif
      }
      auto h = features.middleRows(row, block_size_);
      h.colwise() += block_bias_[k];
      activate(activation_, h);
    }
    return;
  }
  scratch_.resize(m, block_size_);
  for (int k = first_block; k < blocks(); ++k) {
    // h_k = act(W_k phi_{k-1} + b_k), computed as (m x n) = phi_{k-1}^T W_k^T: states on the rows.
    block_products(k, features, scratch_);
    scratch_.rowwise() += block_bias_[k].transpose();
    activate(activation_, scratch_);
    features.middleRows(input_size_ + k * block_size_, block_size_) = scratch_.transpose();
  }
}

void CascadeQNetwork::block_products(int k, const Eigen::Ref<const Eigen::MatrixXf>& features, Eigen::MatrixXf& out) const {
  const int d = block_input_size(k), first = block_recent_first(k);
  const Eigen::MatrixXf& w = block_weights_t_[k];
  if (first == input_size_) {
    out.noalias() = features.topRows(d).transpose() * w;
    return;
  }
  // A fan-in block: the input rows and the recent units' rows, each against its weights' rows.
  out.noalias() = features.topRows(input_size_).transpose() * w.topRows(input_size_);
  out.noalias() += features.middleRows(first, d - input_size_).transpose() * w.bottomRows(d - input_size_);
}

double CascadeQNetwork::frozen_parameters() const {
  double count = 0;
  for (int k = 0; k < blocks(); ++k) count += double(block_input_size(k) + 1) * block_size_;
  return count;
}

void CascadeQNetwork::features(const Eigen::Ref<const Eigen::MatrixXf>& states, Eigen::Ref<Eigen::MatrixXf> out) const {
  out.topRows(input_size_) = states;
  complete_features(out);
}

void CascadeQNetwork::q_values(const Eigen::Ref<const Eigen::MatrixXf>& features, Eigen::Ref<Eigen::MatrixXf> out) const {
  out.noalias() = q_weights_ * features.topRows(feature_size());
  out.colwise() += q_bias_;
}

void CascadeQNetwork::sum_values(const Eigen::Ref<const Eigen::MatrixXf>& features, Eigen::Ref<Eigen::MatrixXf> out) const {
  out.noalias() = sum_weights_ * features.topRows(feature_size());
  out.colwise() += sum_bias_;
}

void CascadeQNetwork::add_block(const Eigen::Ref<const Eigen::MatrixXf>& weights_t, const Eigen::Ref<const Eigen::VectorXf>& bias) {
  const int d = feature_size();
  if (weights_t.rows() != block_input_size(blocks()) || weights_t.cols() != block_size_ || bias.size() != block_size_)
    throw std::invalid_argument("add_block: a block reads the features of its fan-in (all, or the input and the recent units) and has n units");
  block_weights_t_.emplace_back(weights_t);
  if (kernels::kHandKernels && fan_in_ != kAllUnits) {  // row after row, for kernels::unit_products
    Eigen::MatrixXf rows = Eigen::MatrixXf::Zero((block_size_ + 15) / 16 * 16, weights_t.rows());
    rows.topRows(block_size_) = weights_t.transpose();
    block_weights_rows_.push_back(std::move(rows));
  }
  block_bias_.emplace_back(bias);
  // Pad both heads with zero columns for the new units.
  for (Eigen::MatrixXf* head : {&q_weights_, &sum_weights_}) {
    head->conservativeResize(Eigen::NoChange, d + block_size_);
    head->rightCols(block_size_).setZero();
  }
}

void CascadeQNetwork::merge(const Eigen::Ref<const Eigen::MatrixXf>& delta_weights, const Eigen::Ref<const Eigen::VectorXf>& delta_bias) {
  if (delta_weights.rows() != action_count_ || delta_weights.cols() != feature_size() || delta_bias.size() != action_count_)
    throw std::invalid_argument("merge: the delta head reads all current features");
  // Q_i = Q_{i-1} + delta_i (Alg. 1), then the sum head accumulates it (Eq. 2).
  q_weights_ += delta_weights;
  q_bias_ += delta_bias;
  sum_weights_ += q_weights_;
  sum_bias_ += q_bias_;
}

void CascadeQNetwork::set_heads(const Eigen::MatrixXf& q_weights, const Eigen::VectorXf& q_bias,
                                const Eigen::MatrixXf& sum_weights, const Eigen::VectorXf& sum_bias) {
  for (const Eigen::MatrixXf* w : {&q_weights, &sum_weights})
    if (w->rows() != action_count_ || w->cols() != feature_size()) throw std::invalid_argument("set_heads: A x feature_size weights");
  if (q_bias.size() != action_count_ || sum_bias.size() != action_count_) throw std::invalid_argument("set_heads: A biases");
  q_weights_ = q_weights, q_bias_ = q_bias, sum_weights_ = sum_weights, sum_bias_ = sum_bias;
}

bool CascadeQNetwork::heads_finite() const {
  return q_weights_.allFinite() && q_bias_.allFinite() && sum_weights_.allFinite() && sum_bias_.allFinite();
}

}  // namespace micarl
