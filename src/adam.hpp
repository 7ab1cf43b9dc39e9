// Adam with PyTorch's update formulas (torch.optim.Adam, no weight decay, no amsgrad):
//   m <- b1 m + (1-b1) g,  v <- b2 v + (1-b2) g^2,
//   p <- p - (lr / (1-b1^t)) * m / (sqrt(v) / sqrt(1-b2^t) + eps).
// The parameters are one flat float vector (the trainable weights laid out contiguously).
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace micarl {

struct AdamSettings {
  double lr = 1e-3, beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
};

class Adam {
 public:
  using Settings = AdamSettings;

  explicit Adam(Eigen::Index size = 0, Settings settings = {}) : settings_(settings) { resize(size); }

  // Fresh state (zero moments, t = 0) for `size` parameters.
  void resize(Eigen::Index size) {
    m_.setZero(size);
    v_.setZero(size);
    t_ = 0;
  }
  void reset() { resize(m_.size()); }

  const Settings& settings() const { return settings_; }
  long steps() const { return t_; }

  // The moments and step count (a checkpoint saves and restores them).
  const Eigen::ArrayXf& first_moment() const { return m_; }
  const Eigen::ArrayXf& second_moment() const { return v_; }
  void restore(const Eigen::ArrayXf& m, const Eigen::ArrayXf& v, long t) { m_ = m, v_ = v, t_ = t; }

  // One pass over memory, chunk by chunk: each chunk of m, v, p and g stays in the first-level
  // cache between its three updates, so a step reads and writes every weight once (MicaRL's
  // n = 50 blocks have ~270 000 trainable weights, more than the second-level cache holds).
  // The expressions are element-wise, so chunking does not change a single bit.
  void step(Eigen::Ref<Eigen::VectorXf> params, const Eigen::Ref<const Eigen::VectorXf>& grad) {
    ++t_;
    const float b1 = static_cast<float>(settings_.beta1), b2 = static_cast<float>(settings_.beta2);
    const double bias_correction1 = 1 - std::pow(settings_.beta1, static_cast<double>(t_));
    const double bias_correction2 = 1 - std::pow(settings_.beta2, static_cast<double>(t_));
    const float step_size = static_cast<float>(settings_.lr / bias_correction1);
    const float sqrt_bc2 = static_cast<float>(std::sqrt(bias_correction2));
    const float eps = static_cast<float>(settings_.eps);
    constexpr Eigen::Index kChunk = 1024;
    for (Eigen::Index first = 0; first < m_.size(); first += kChunk) {
      const Eigen::Index count = std::min(kChunk, m_.size() - first);
      auto m = m_.segment(first, count);
      auto v = v_.segment(first, count);
      const auto g = grad.segment(first, count).array();
      auto p = params.segment(first, count).array();
      m = b1 * m + (1 - b1) * g;
      v = b2 * v + (1 - b2) * g.square();
      p -= step_size * m / (v.sqrt() / sqrt_bc2 + eps);
    }
  }

 private:
  Settings settings_;
  Eigen::ArrayXf m_, v_;
  long t_ = 0;
};

}  // namespace micarl
