// The paper's cascade network (Sec. 3, "Implementation details"; paper/settings.md, section 2).
//
// Features phi_i(s) = concat(s, h_1(s), ..., h_i(s)): the raw input followed by every hidden
// block. Block h_k has n units, one dense layer reading all of phi_{k-1}(s), then the activation.
// Blocks are frozen once added.
//
// With a fan-in m (--fan-in, the variant Sec. 4 announces and the authors' code has as
// `nb_inputs`, paper/settings.md): block k reads the d inputs and the m most recent hidden units
// only, rows [0, d) and [d + k n - m, d + k n) of phi_{k-1}; with k n <= m that is all of
// phi_{k-1}, the paper's cascade. The heads read every feature either way. Two linear heads (with biases) read the whole feature vector:
//   Q head    q_weights * phi + q_bias      = Q_{i}(s, .)                  (the last Q-function)
//   sum head  sum_weights * phi + sum_bias  = sum_{k<=i} Q_k(s, .)         (drives the policy)
// Both start at zero. Every matrix is float32 and column-per-state: a batch of m states is an
// (input_size x m) matrix, its features a (feature_size x m) matrix.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <string>
#include <vector>

namespace micarl {

enum class Activation { tanh, relu };

Activation parse_activation(const std::string& name);  // "tanh" | "relu"; std::invalid_argument otherwise
const char* activation_name(Activation a);

class CascadeQNetwork {
 public:
  // fan_in: hidden units a block reads (besides the inputs); kAllUnits, every one (the paper's).
  static constexpr int kAllUnits = -1;
  CascadeQNetwork(int input_size, int action_count, int block_size, Activation activation, int fan_in = kAllUnits);

  int input_size() const { return input_size_; }
  int action_count() const { return action_count_; }
  int block_size() const { return block_size_; }
  Activation activation() const { return activation_; }
  int blocks() const { return static_cast<int>(block_weights_t_.size()); }
  int hidden_units() const { return blocks() * block_size_; }
  int feature_size() const { return input_size_ + hidden_units(); }
  int fan_in() const { return fan_in_; }
  // The hidden units block k (0-based) reads: blocks 0..k-1, or their last fan_in units.
  int block_recent_units(int k) const {
    const int before = k * block_size_;
    return fan_in_ == kAllUnits ? before : std::min(fan_in_, before);
  }
  // Features read by block k: the input and its recent units (rows [0, input_size) and
  // [block_recent_first(k), input_size + k n) of the features); the two ranges are one when the
  // block reads every earlier unit.
  int block_input_size(int k) const { return input_size_ + block_recent_units(k); }
  int block_recent_first(int k) const { return input_size_ + k * block_size_ - block_recent_units(k); }
  // The frozen blocks' weights and biases: what acting multiplies per state (the tests check it
  // against the sizes a fan-in gives; micarl_limits.cpp counts the same from the settings).
  double frozen_parameters() const;

  // Frozen block k (0-based): weights stored transposed, (block_input_size(k) x n), one column per
  // unit (so that the products below put the states on the rows of the matrix kernel), bias (n).
  const Eigen::MatrixXf& block_weights_t(int k) const { return block_weights_t_[k]; }
  const Eigen::VectorXf& block_bias(int k) const { return block_bias_[k]; }

  const Eigen::MatrixXf& q_weights() const { return q_weights_; }      // A x feature_size
  const Eigen::VectorXf& q_bias() const { return q_bias_; }            // A
  const Eigen::MatrixXf& sum_weights() const { return sum_weights_; }  // A x feature_size
  const Eigen::VectorXf& sum_bias() const { return sum_bias_; }        // A

  // phi(s): `features` is (feature_size x m) whose first input_size rows already hold the states;
  // the rows of every block are computed in place, block after block.
  void complete_features(Eigen::Ref<Eigen::MatrixXf> features) const;
  // The same, computing only the blocks from `first_block` on (rows before them are given).
  void complete_features(Eigen::Ref<Eigen::MatrixXf> features, int first_block) const;
  // phi(s) of states (input_size x m) into features (feature_size x m).
  void features(const Eigen::Ref<const Eigen::MatrixXf>& states, Eigen::Ref<Eigen::MatrixXf> features) const;

  // Head outputs (A x m) from features (feature_size x m).
  void q_values(const Eigen::Ref<const Eigen::MatrixXf>& features, Eigen::Ref<Eigen::MatrixXf> out) const;
  void sum_values(const Eigen::Ref<const Eigen::MatrixXf>& features, Eigen::Ref<Eigen::MatrixXf> out) const;

  // Alg. 1 "add n neurons": appends a frozen block reading the current features it reads
  // (block_input_size(blocks()) of them: all, or the input and the recent units), given by its
  // transposed weights (that many rows x n) and bias (n); both heads are padded with zero columns
  // for the new units (so their outputs do not change).
  void add_block(const Eigen::Ref<const Eigen::MatrixXf>& weights_t, const Eigen::Ref<const Eigen::VectorXf>& bias);

  // Alg. 1 last line and Eq. 2: with delta = delta_weights * phi + delta_bias over the current
  // features (after add_block), Q head <- Q head + delta, then sum head <- sum head + Q head.
  void merge(const Eigen::Ref<const Eigen::MatrixXf>& delta_weights, const Eigen::Ref<const Eigen::VectorXf>& delta_bias);

  // Both heads at once (a checkpoint restores them after re-adding the blocks): A x feature_size
  // weights and A biases each.
  void set_heads(const Eigen::MatrixXf& q_weights, const Eigen::VectorXf& q_bias, const Eigen::MatrixXf& sum_weights,
                 const Eigen::VectorXf& sum_bias);

  // True when every weight and bias of both heads is finite.
  bool heads_finite() const;

  // Portable build: batches of fewer states than this go through micarl_kernels.hpp's dot
  // products, larger ones through Eigen's matrix product (each is the faster one there). With
  // the AVX-512 kernels every batch goes through them.
  static constexpr int kSmallBatch = 16;

  // The activation in place (pre-activation in, output out).
  static void activate(Activation a, Eigen::Ref<Eigen::MatrixXf> u);

 private:
  // Block k's pre-activations (m x n, states on the rows) by Eigen's products (the portable
  // build's many-state path): over rows [0, d), or a fan-in block's two input ranges.
  void block_products(int k, const Eigen::Ref<const Eigen::MatrixXf>& features, Eigen::MatrixXf& out) const;

  int input_size_, action_count_, block_size_;
  Activation activation_;
  int fan_in_;
  std::vector<Eigen::MatrixXf> block_weights_t_;
  // With a fan-in and the AVX-512 kernels: each block's weights transposed back, one column of
  // n units (rows padded to 16) per feature it reads, for kernels::unit_products.
  std::vector<Eigen::MatrixXf> block_weights_rows_;
  std::vector<Eigen::VectorXf> block_bias_;
  Eigen::MatrixXf q_weights_, sum_weights_;
  Eigen::VectorXf q_bias_, sum_bias_;
  mutable Eigen::MatrixXf scratch_;  // (m x n) block outputs before they are stored as rows
  mutable Eigen::MatrixXf recent_;   // (n x m) a fan-in block's products over its recent units
  mutable std::vector<const float*> columns_, recent_columns_;  // the states' columns, for the kernels
};

}  // namespace micarl
