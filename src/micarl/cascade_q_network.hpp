// The paper's cascade network (Sec. 3, "Implementation details"; paper/settings.md, section 2).
//
// Features phi_i(s) = concat(s, h_1(s), ..., h_i(s)): the raw input followed by every hidden
// block. Block h_k has n units, one dense layer reading all of phi_{k-1}(s), then the activation.
// Blocks are frozen once added. Two linear heads (with biases) read the whole feature vector:
//   Q head    q_weights * phi + q_bias      = Q_{i}(s, .)                  (the last Q-function)
//   sum head  sum_weights * phi + sum_bias  = sum_{k<=i} Q_k(s, .)         (drives the policy)
// Both start at zero. Every matrix is float32 and column-per-state: a batch of m states is an
// (input_size x m) matrix, its features a (feature_size x m) matrix.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

namespace micarl {

enum class Activation { tanh, relu };

Activation parse_activation(const std::string& name);  // "tanh" | "relu"; std::invalid_argument otherwise
const char* activation_name(Activation a);

class CascadeQNetwork {
 public:
  CascadeQNetwork(int input_size, int action_count, int block_size, Activation activation);

  int input_size() const { return input_size_; }
  int action_count() const { return action_count_; }
  int block_size() const { return block_size_; }
  Activation activation() const { return activation_; }
  int blocks() const { return static_cast<int>(block_weights_t_.size()); }
  int hidden_units() const { return blocks() * block_size_; }
  int feature_size() const { return input_size_ + hidden_units(); }
  // Features read by block k (0-based): the input and blocks 0..k-1.
  int block_input_size(int k) const { return input_size_ + k * block_size_; }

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

  // Alg. 1 "add n neurons": appends a frozen block reading all current features, given by its
  // transposed weights (feature_size x n) and bias (n); both heads are padded with zero columns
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
  int input_size_, action_count_, block_size_;
  Activation activation_;
  std::vector<Eigen::MatrixXf> block_weights_t_;
  std::vector<Eigen::VectorXf> block_bias_;
  Eigen::MatrixXf q_weights_, sum_weights_;
  Eigen::VectorXf q_bias_, sum_bias_;
  mutable Eigen::MatrixXf scratch_;  // (m x n) block outputs before they are stored as rows
  mutable std::vector<const float*> columns_;  // the states' columns, for the kernels
};

}  // namespace micarl
