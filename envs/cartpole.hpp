// CartPole-v1, as in Gymnasium's classic_control/cartpole.py (Euler integrator).
//
// Gymnasium computes the step with np.cos, np.sin and np.square(x) (= x*x, written so here), in
// the order kept below. Replayed against its reference file, every step agrees to 4.4e-16; the
// remaining last-bit differences come from NumPy's cos/sin, see README.md.
#pragma once
#include <cmath>

#include "environment.hpp"

namespace micarl {

class CartPole final : public Environment {
 public:
  static constexpr double gravity = 9.8;
  static constexpr double masscart = 1.0;
  static constexpr double masspole = 0.1;
  static constexpr double total_mass = masspole + masscart;
  static constexpr double length = 0.5;  // half the pole's length
  static constexpr double polemass_length = masspole * length;
  static constexpr double force_mag = 10.0;
  static constexpr double tau = 0.02;  // seconds between state updates
  static constexpr double theta_threshold_radians = 12 * 2 * M_PI / 360;
  static constexpr double x_threshold = 2.4;

  const char* id() const override { return "CartPole-v1"; }
  int observation_size() const override { return 4; }
  int action_count() const override { return 2; }
  int state_size() const override { return 4; }
  int max_episode_steps() const override { return 500; }
  double max_abs_reward() const override { return 1.0; }

  void observe(float* o) const override {
    for (int k = 0; k < 4; ++k) o[k] = static_cast<float>(state_[k]);
  }
  void set_state(const double* s) override {
    for (int k = 0; k < 4; ++k) state_[k] = s[k];
  }
  void get_state(double* s) const override {
    for (int k = 0; k < 4; ++k) s[k] = state_[k];
  }

 protected:
  void draw_initial_state(Rng& rng) override {
    for (double& v : state_) v = rng.uniform(-0.05, 0.05);
  }

  Step advance(int action) override {
    double x = state_[0], x_dot = state_[1], theta = state_[2], theta_dot = state_[3];
    const double force = action == 1 ? force_mag : -force_mag;
    const double costheta = std::cos(theta);
    const double sintheta = std::sin(theta);
    const double temp = (force + polemass_length * (theta_dot * theta_dot) * sintheta) / total_mass;
    const double thetaacc = (gravity * sintheta - costheta * temp) /
                            (length * (4.0 / 3.0 - masspole * (costheta * costheta) / total_mass));
    const double xacc = temp - polemass_length * thetaacc * costheta / total_mass;
    // kinematics_integrator == "euler"
    x = x + tau * x_dot;
    x_dot = x_dot + tau * xacc;
    theta = theta + tau * theta_dot;
    theta_dot = theta_dot + tau * thetaacc;
    state_[0] = x, state_[1] = x_dot, state_[2] = theta, state_[3] = theta_dot;

    Step out;
    out.terminated = x < -x_threshold || x > x_threshold || theta < -theta_threshold_radians ||
                     theta > theta_threshold_radians;
    out.reward = 1.0;  // also on the step that terminates
    return out;
  }

 private:
  double state_[4] = {0, 0, 0, 0};
};

}  // namespace micarl
