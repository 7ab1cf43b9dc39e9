// Adam for MicaRL's training loop: adam.hpp's formulas (torch.optim.Adam, no weight decay, no
// amsgrad) in one pass over memory, so that each step reads and writes every trainable weight
// once instead of three times (at n = 50 there are ~270 000 of them, more than the second-level
// cache holds, and a step comes after only 64 states' worth of products).
//   m <- b1 m + (1-b1) g,  v <- b2 v + (1-b2) g^2,
//   p <- p - (lr / (1-b1^t)) * m / (sqrt(v) / sqrt(1-b2^t) + eps).
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "adam.hpp"

namespace micarl {

class OnePassAdam {
 public:
  explicit OnePassAdam(AdamSettings settings = {}) : settings_(settings) {}

  // Fresh state (zero moments, t = 0) for `size` parameters.
  void reset(Eigen::Index size) {
    m_.setZero(size);
    v_.setZero(size);
    t_ = 0;
  }
  long steps() const { return t_; }

  // The same expressions as Adam::step, evaluated chunk by chunk (so bit for bit the same
  // result), each chunk staying in the first-level cache between its three updates.
  void step(float* p, const float* g) {
    ++t_;
    const float b1 = static_cast<float>(settings_.beta1), b2 = static_cast<float>(settings_.beta2);
    const double bias_correction1 = 1 - std::pow(settings_.beta1, static_cast<double>(t_));
    const double bias_correction2 = 1 - std::pow(settings_.beta2, static_cast<double>(t_));
    const float step_size = static_cast<float>(settings_.lr / bias_correction1);
    const float sqrt_bc2 = static_cast<float>(std::sqrt(bias_correction2));
    const float eps = static_cast<float>(settings_.eps);
    constexpr Eigen::Index kChunk = 1024;
    const Eigen::Index size = m_.size();
    for (Eigen::Index first = 0; first < size; first += kChunk) {
      const Eigen::Index count = std::min(kChunk, size - first);
      auto m = m_.segment(first, count);
      auto v = v_.segment(first, count);
      const Eigen::Map<const Eigen::ArrayXf> grad(g + first, count);
      Eigen::Map<Eigen::ArrayXf> params(p + first, count);
      m = b1 * m + (1 - b1) * grad;
      v = b2 * v + (1 - b2) * grad.square();
      params -= step_size * m / (v.sqrt() / sqrt_bc2 + eps);
    }
  }

 private:
  AdamSettings settings_;
  Eigen::ArrayXf m_, v_;
  long t_ = 0;
};

}  // namespace micarl
