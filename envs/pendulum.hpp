// Pendulum-v1, as in Gymnasium's classic_control/pendulum.py, with the paper's discrete actions:
// action 0, 1, 2 applies the torque -2, 0, +2.
//
// The reward is computed on the state before the step; th is not wrapped in the state (only in
// the reward, through angle_normalize). The task never terminates; it is truncated at 200 steps.
// Expressions keep NumPy's evaluation order. The reward's x**2 is the C library's pow(x, 2):
// on the reference file the rewards where pow and x*x differ side with pow (contrast
// acrobot.hpp). np.sin/np.cos: see README.md.
#pragma once
#include <cmath>

#include "environment.hpp"
#include "numpy_scalar.hpp"

namespace micarl {

class Pendulum final : public Environment {
 public:
  static constexpr double max_speed = 8;
  static constexpr double max_torque = 2.0;
  static constexpr double dt = 0.05;
  static constexpr double g = 10.0;
  static constexpr double m = 1.0;
  static constexpr double l = 1.0;

  static constexpr double TORQUES[3] = {-2.0, 0.0, +2.0};  // the discrete actions

  const char* id() const override { return "Pendulum-v1"; }
  int observation_size() const override { return 3; }
  int action_count() const override { return 3; }
  int state_size() const override { return 2; }
  int max_episode_steps() const override { return 200; }
  // pi^2 + 0.1 * 8^2 + 0.001 * 2^2: the angle is normalised, the speed clipped, the torque +-2.
  double max_abs_reward() const override { return M_PI * M_PI + 0.1 * 64 + 0.001 * 4; }

  // _get_obs: [cos(theta), sin(theta), thetadot].
  void observe(float* o) const override {
    o[0] = static_cast<float>(cos_th_);
    o[1] = static_cast<float>(sin_th_);
    o[2] = static_cast<float>(state_[1]);
  }
  void set_state(const double* s) override {
    state_[0] = s[0], state_[1] = s[1];
    update_trig();
  }
  void get_state(double* s) const override { s[0] = state_[0], s[1] = state_[1]; }

  // ((x + pi) % (2 pi)) - pi, with NumPy's floored modulo.
  static double angle_normalize(double x) { return numpy::remainder(x + M_PI, 2 * M_PI) - M_PI; }

  static double clip(double x, double low, double high) {
    const double lower = x < low ? low : x;
    return lower > high ? high : lower;
  }

 protected:
  // th ~ U(-pi, pi), thdot ~ U(-1, 1).
  void draw_initial_state(Rng& rng) override {
    state_[0] = rng.uniform(-M_PI, M_PI);
    state_[1] = rng.uniform(-1.0, 1.0);
    update_trig();
  }

  Step advance(int action) override {
    const double th = state_[0], thdot = state_[1];
    const double u = clip(TORQUES[action], -max_torque, max_torque);
    // u**2 is pow(u, 2) too, but for the three torques that is exactly u*u.
    const double costs = numpy::power2(angle_normalize(th)) + 0.1 * numpy::power2(thdot) + 0.001 * sq(u);

    double newthdot = thdot + (3 * g / (2 * l) * sin_th_ + 3.0 / (m * sq(l)) * u) * dt;  // sin(th)
    newthdot = clip(newthdot, -max_speed, max_speed);
    const double newth = th + newthdot * dt;
    state_[0] = newth, state_[1] = newthdot;
    update_trig();

    Step out;
    out.reward = -costs;
    return out;  // never terminated
  }

 private:
  static constexpr double sq(double x) { return x * x; }

  // cos and sin of the current th, computed once per state (one sincos call): the observation
  // and the next step's sin(th) both use them.
  void update_trig() {
    cos_th_ = std::cos(state_[0]);
    sin_th_ = std::sin(state_[0]);
  }

  double state_[2] = {0, 0};
  double cos_th_ = 1, sin_th_ = 0;
};

}  // namespace micarl
