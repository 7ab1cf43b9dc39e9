#include "baselines/mlp.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace micarl {

Mlp::Mlp(std::vector<int> sizes, Rng& rng) : sizes_(std::move(sizes)) {
  if (sizes_.size() < 2) throw std::invalid_argument("an MLP needs at least an input and an output size");
  for (int s : sizes_)
    if (s <= 0) throw std::invalid_argument("MLP layer sizes must be positive (got " + std::to_string(s) + ")");
  Eigen::Index total = 0;
  for (int l = 0; l < layers(); ++l) {
    offset_.push_back(total);
    total += weight_size(l) + sizes_[l + 1];
  }
  params_.resize(total);
  // PyTorch's nn.Linear.reset_parameters: kaiming_uniform(a = sqrt 5) on the weights is a bound of
  // 1/sqrt(fan_in), and the bias uses the same bound.
  for (int l = 0; l < layers(); ++l) {
    const double bound = 1.0 / std::sqrt(static_cast<double>(sizes_[l]));
    auto w = weight(l);
    for (Eigen::Index k = 0; k < w.size(); ++k) w.data()[k] = static_cast<float>(rng.uniform(-bound, bound));
    auto b = bias(l);
    for (Eigen::Index k = 0; k < b.size(); ++k) b[k] = static_cast<float>(rng.uniform(-bound, bound));
  }
}

int Mlp::hidden_units() const {
  int total = 0;
  for (std::size_t l = 1; l + 1 < sizes_.size(); ++l) total += sizes_[l];
  return total;
}

void Mlp::forward(const Eigen::Ref<const Eigen::MatrixXf>& input, MlpWorkspace& ws) const {
  const int m = static_cast<int>(input.cols());
  ws.activation.resize(sizes_.size());
  ws.error.resize(layers());
  // Buffers grow to the largest batch seen and are then reused through leftCols(m).
  for (std::size_t l = 0; l < sizes_.size(); ++l)
    if (ws.activation[l].rows() != sizes_[l] || ws.activation[l].cols() < m) ws.activation[l].resize(sizes_[l], m);
  ws.batch = m;
  ws.activation[0].leftCols(m) = input;
  for (int l = 0; l < layers(); ++l) {
    auto out = ws.activation[l + 1].leftCols(m);
    out.noalias() = weight(l) * ws.activation[l].leftCols(m);
    out.colwise() += bias(l);
    if (l + 1 < layers()) out = out.cwiseMax(0.0f);  // ReLU on hidden layers only
  }
}

void Mlp::backward(const Eigen::Ref<const Eigen::MatrixXf>& output_grad, MlpWorkspace& ws, Eigen::Ref<Eigen::VectorXf> grad) const {
  const int m = ws.batch;
  for (int l = 0; l < layers(); ++l)
    if (ws.error[l].rows() != sizes_[l + 1] || ws.error[l].cols() < m) ws.error[l].resize(sizes_[l + 1], m);
  ws.error[layers() - 1].leftCols(m) = output_grad;  // linear output layer
  for (int l = layers() - 1; l >= 0; --l) {
    const auto err = ws.error[l].leftCols(m);
    const auto in = ws.activation[l].leftCols(m);
    weight(l, grad).noalias() = err * in.transpose();
    bias(l, grad) = err.rowwise().sum();
    if (l == 0) break;
    // Through W_l, then through the ReLU of layer l-1 (its output is `in`; derivative 1 where > 0).
    auto below = ws.error[l - 1].leftCols(m);
    below.noalias() = weight(l).transpose() * err;
    below = (in.array() > 0.0f).select(below, 0.0f);
  }
}

}  // namespace micarl
