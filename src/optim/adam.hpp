// Adam with PyTorch's update formulas (torch.optim.Adam, no weight decay, no amsgrad):
//   m <- b1 m + (1-b1) g,  v <- b2 v + (1-b2) g^2,
//   p <- p - (lr / (1-b1^t)) * m / (sqrt(v) / sqrt(1-b2^t) + eps).
// The parameters are one flat float vector (the trainable weights laid out contiguously).
// A step is `begin_step` (t <- t+1 and the step's float constants) then the element-wise update
// of every segment; `step` does both for the whole vector. MicaRL's training kernels apply the
// same update to the weights they have just computed the gradient of, so the result is the same
// bit for bit (tests/test_kernels.cpp checks it).
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace micarl {

struct AdamSettings {
  double lr = 1e-3, beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
  // The constants 1 - beta: false (every run of this package), 1 - float(beta) in float; true,
  // torch.optim.Adam's rounding, 1 - beta in double rounded to float (for 0.999: 0.00099998713
  // against 0.0010000000475). Only tests/test_authors_iteration.cpp sets it, to show that this
  // is the one difference from the authors' code beyond the products' rounding.
  bool one_minus_beta_in_double = false;
};

// The float constants of step t. Every implementation of the update (Adam::update below, the
// fused kernels of micarl_kernels_avx512.cpp) computes the formulas above in this order, rounded
// to float after each operation: b1*m + (1-b1)*g; b2*v + (1-b2)*(g*g);
// p - (step_size*m) / (sqrt(v)/sqrt_bc2 + eps).
struct AdamStep {
  float b1, b2, one_minus_b1, one_minus_b2, step_size, sqrt_bc2, eps;

  // One element: its moments and parameter, from its gradient g.
  void apply(float& p, float& m, float& v, float g) const {
    m = b1 * m + one_minus_b1 * g;
    v = b2 * v + one_minus_b2 * (g * g);
    p -= step_size * m / (std::sqrt(v) / sqrt_bc2 + eps);
  }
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
  Eigen::Index size() const { return m_.size(); }
  float* first_moment_data() { return m_.data(); }   // for the fused kernels
  float* second_moment_data() { return v_.data(); }

  // The moments and step count (a checkpoint saves and restores them).
  const Eigen::ArrayXf& first_moment() const { return m_; }
  const Eigen::ArrayXf& second_moment() const { return v_; }
  void restore(const Eigen::ArrayXf& m, const Eigen::ArrayXf& v, long t) { m_ = m, v_ = v, t_ = t; }

  // t <- t + 1; the constants of that step.
  AdamStep begin_step() {
    ++t_;
    AdamStep c;
    c.b1 = static_cast<float>(settings_.beta1);
    c.b2 = static_cast<float>(settings_.beta2);
    c.one_minus_b1 = settings_.one_minus_beta_in_double ? static_cast<float>(1 - settings_.beta1) : 1 - c.b1;
    c.one_minus_b2 = settings_.one_minus_beta_in_double ? static_cast<float>(1 - settings_.beta2) : 1 - c.b2;
    const double bias_correction1 = 1 - std::pow(settings_.beta1, static_cast<double>(t_));
    const double bias_correction2 = 1 - std::pow(settings_.beta2, static_cast<double>(t_));
    c.step_size = static_cast<float>(settings_.lr / bias_correction1);
    c.sqrt_bc2 = static_cast<float>(std::sqrt(bias_correction2));
    c.eps = static_cast<float>(settings_.eps);
    return c;
  }

  // The update of elements [first, first + count) of the parameters, with their gradient: one
  // pass over memory, each element's m, v and p updated together. Written element by element so
  // that every element gets the same IEEE operations whether the compiler vectorises it or not
  // (sqrt included: -fno-math-errno lets GCC use the exact vector square root, where Eigen's
  // array sqrt is an rsqrt approximation in vector lanes and exact in the scalar ones), and so
  // that the fused kernels can reproduce it bit for bit whatever the alignment.
  void update(const AdamStep& c, float* __restrict params, const float* __restrict grad, Eigen::Index first,
              Eigen::Index count) {
    float* __restrict m = m_.data();
    float* __restrict v = v_.data();
    for (Eigen::Index i = first; i < first + count; ++i) c.apply(params[i], m[i], v[i], grad[i]);
  }

  // One whole step.
  void step(Eigen::Ref<Eigen::VectorXf> params, const Eigen::Ref<const Eigen::VectorXf>& grad) {
    const AdamStep c = begin_step();
    update(c, params.data(), grad.data(), 0, m_.size());
  }

 private:
  Settings settings_;
  Eigen::ArrayXf m_, v_;
  long t_ = 0;
};

}  // namespace micarl
