// RMSprop with PyTorch's update formulas (torch.optim.RMSprop: not centered, no momentum,
// eps added outside the square root):  v <- alpha v + (1-alpha) g^2,  p <- p - lr g / (sqrt(v) + eps).
#pragma once
#include <Eigen/Core>

namespace micarl {

struct RMSpropSettings {
  double lr = 7e-4, alpha = 0.99, eps = 1e-8;
};

class RMSprop {
 public:
  using Settings = RMSpropSettings;

  explicit RMSprop(Eigen::Index size = 0, Settings settings = {}) : settings_(settings) { resize(size); }

  void resize(Eigen::Index size) { square_avg_.setZero(size); }
  const Settings& settings() const { return settings_; }

  // The running average of squared gradients (a checkpoint saves and restores it).
  const Eigen::ArrayXf& square_average() const { return square_avg_; }
  void restore(const Eigen::ArrayXf& square_avg) { square_avg_ = square_avg; }

  void step(Eigen::Ref<Eigen::VectorXf> params, const Eigen::Ref<const Eigen::VectorXf>& grad) {
    const float alpha = static_cast<float>(settings_.alpha);
    const float lr = static_cast<float>(settings_.lr), eps = static_cast<float>(settings_.eps);
    square_avg_ = alpha * square_avg_ + (1 - alpha) * grad.array().square();
    params.array() -= lr * grad.array() / (square_avg_.sqrt() + eps);
  }

 private:
  Settings settings_;
  Eigen::ArrayXf square_avg_;
};

}  // namespace micarl
