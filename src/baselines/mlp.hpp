// A small dense network for the baselines (DQN, A2C): ReLU hidden layers, a linear output.
//
// Batches are matrices with one column per sample (features x batch), so every layer is one
// Eigen matrix product. All weights and biases live in one flat float vector (layer by layer:
// W_l column-major, then b_l), so an optimizer updates the whole network in one call and a
// gradient is a vector of the same layout. Initialisation is PyTorch's nn.Linear default:
// weights and biases uniform in +-1/sqrt(fan_in).
//
// The per-batch buffers (activations, back-propagated errors) live in an MlpWorkspace owned by
// the caller, one per use (acting, training, target), so the hot paths never allocate once a
// workspace has seen its largest batch.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "common/rng.hpp"

namespace micarl {

struct MlpWorkspace {
  int batch = 0;                            // columns of the last forward pass
  std::vector<Eigen::MatrixXf> activation;  // [0] input copy, [l] output of layer l (after ReLU; the last is linear)
  std::vector<Eigen::MatrixXf> error;       // [l] dLoss/d(pre-activation of layer l)

  // The network's output of the last forward pass (outputs x batch).
  Eigen::Block<const Eigen::MatrixXf, Eigen::Dynamic, Eigen::Dynamic, true> output() const {
    return activation.back().leftCols(batch);
  }
};

class Mlp {
 public:
  using WeightMap = Eigen::Map<Eigen::MatrixXf>;
  using ConstWeightMap = Eigen::Map<const Eigen::MatrixXf>;
  using BiasMap = Eigen::Map<Eigen::VectorXf>;
  using ConstBiasMap = Eigen::Map<const Eigen::VectorXf>;

  Mlp() = default;
  // sizes = {inputs, hidden..., outputs}; parameters drawn from `rng` (PyTorch's default init).
  Mlp(std::vector<int> sizes, Rng& rng);

  const std::vector<int>& sizes() const { return sizes_; }
  int layers() const { return static_cast<int>(sizes_.size()) - 1; }
  int input_size() const { return sizes_.front(); }
  int output_size() const { return sizes_.back(); }
  int hidden_units() const;
  Eigen::Index parameter_count() const { return params_.size(); }

  Eigen::VectorXf& parameters() { return params_; }
  const Eigen::VectorXf& parameters() const { return params_; }

  // Views of layer l (0-based) inside the parameters, or inside a gradient vector of the same layout.
  WeightMap weight(int l) { return weight(l, params_); }
  ConstWeightMap weight(int l) const { return ConstWeightMap(params_.data() + offset_[l], sizes_[l + 1], sizes_[l]); }
  BiasMap bias(int l) { return bias(l, params_); }
  ConstBiasMap bias(int l) const { return ConstBiasMap(params_.data() + offset_[l] + weight_size(l), sizes_[l + 1]); }
  WeightMap weight(int l, Eigen::Ref<Eigen::VectorXf> flat) const { return WeightMap(flat.data() + offset_[l], sizes_[l + 1], sizes_[l]); }
  BiasMap bias(int l, Eigen::Ref<Eigen::VectorXf> flat) const { return BiasMap(flat.data() + offset_[l] + weight_size(l), sizes_[l + 1]); }

  // Forward pass on `input` (inputs x batch); the result is ws.output(). Keeps what backward needs.
  void forward(const Eigen::Ref<const Eigen::MatrixXf>& input, MlpWorkspace& ws) const;

  // Given dLoss/dOutput (outputs x batch of the last forward pass on `ws`), writes dLoss/dParameters
  // into `grad` (parameter_count() values, overwritten).
  void backward(const Eigen::Ref<const Eigen::MatrixXf>& output_grad, MlpWorkspace& ws, Eigen::Ref<Eigen::VectorXf> grad) const;

 private:
  Eigen::Index weight_size(int l) const { return static_cast<Eigen::Index>(sizes_[l + 1]) * sizes_[l]; }

  std::vector<int> sizes_;
  std::vector<Eigen::Index> offset_;  // start of layer l in the flat vector
  Eigen::VectorXf params_;
};

// target <- (1 - tau) target + tau source, parameter by parameter (same layout).
inline void soft_update(Mlp& target, const Mlp& source, double tau) {
  const float t = static_cast<float>(tau);
  target.parameters() = (1 - t) * target.parameters() + t * source.parameters();
}

}  // namespace micarl
