// Acrobot-v1, as in Gymnasium's classic_control/acrobot.py with book_or_nips = "book".
//
// One step is one RK4 step of dt = 0.2 on the state augmented with the torque (Gymnasium's rk4
// helper with t = [0, dt]), then both angles are wrapped into [-pi, pi] and the velocities are
// bounded. Expressions keep NumPy's evaluation order (Python's left-to-right * / + -), so that
// with -ffp-contract=off every rounding matches. x**2 is written sq(x) = x*x: on the reference
// file, the steps where x*x and the C library's pow(x, 2) differ side with x*x (contrast
// pendulum.hpp). cos and sin are NumPy's ufuncs in Gymnasium; the reference's differ from the C
// library's by 1-2 ulps at times, see README.md.
#pragma once
#include <cmath>

#include "environment.hpp"

namespace micarl {

class Acrobot final : public Environment {
 public:
  static constexpr double dt = 0.2;

  static constexpr double LINK_LENGTH_1 = 1.0;   // [m]
  static constexpr double LINK_LENGTH_2 = 1.0;   // [m]
  static constexpr double LINK_MASS_1 = 1.0;     // [kg] mass of link 1
  static constexpr double LINK_MASS_2 = 1.0;     // [kg] mass of link 2
  static constexpr double LINK_COM_POS_1 = 0.5;  // [m] position of the center of mass of link 1
  static constexpr double LINK_COM_POS_2 = 0.5;  // [m] position of the center of mass of link 2
  static constexpr double LINK_MOI = 1.0;        // moments of inertia for both links

  static constexpr double pi = M_PI;
  static constexpr double MAX_VEL_1 = 4 * pi;
  static constexpr double MAX_VEL_2 = 9 * pi;

  static constexpr double AVAIL_TORQUE[3] = {-1.0, 0.0, +1.0};

  const char* id() const override { return "Acrobot-v1"; }
  int observation_size() const override { return 6; }
  int action_count() const override { return 3; }
  int state_size() const override { return 4; }
  int max_episode_steps() const override { return 500; }
  double max_abs_reward() const override { return 1.0; }

  // _get_ob: [cos(theta1), sin(theta1), cos(theta2), sin(theta2), dtheta1, dtheta2].
  void observe(float* o) const override {
    o[0] = static_cast<float>(cos_[0]);
    o[1] = static_cast<float>(sin_[0]);
    o[2] = static_cast<float>(cos_[1]);
    o[3] = static_cast<float>(sin_[1]);
    o[4] = static_cast<float>(state_[2]);
    o[5] = static_cast<float>(state_[3]);
  }
  void set_state(const double* s) override {
    for (int k = 0; k < 4; ++k) state_[k] = s[k];
    update_trig();
  }
  void get_state(double* s) const override {
    for (int k = 0; k < 4; ++k) s[k] = state_[k];
  }

  // Gymnasium's wrap(): shifts x by whole periods M - m until m <= x <= M.
  static double wrap(double x, double m, double M) {
    const double diff = M - m;
    while (x > M) x = x - diff;
    while (x < m) x = x + diff;
    return x;
  }

  // Gymnasium's bound(): min(max(x, m), M) with Python's min/max (the first argument wins ties).
  static double bound(double x, double m, double M) {
    const double lower = m > x ? m : x;
    return M < lower ? M : lower;
  }

 protected:
  // U(-0.1, 0.1)^4, then .astype(np.float32): the reset state is float32-representable.
  // The floats are volatile because GCC 12.2's -O3 vectoriser (seen with -march=native here,
  // and with -mavx2) otherwise drops the rounding of this double -> float -> double round trip,
  // even through a float array; test_environments.cpp checks that the values are float32.
  void draw_initial_state(Rng& rng) override {
    volatile float drawn[4];
    for (volatile float& v : drawn) v = static_cast<float>(rng.uniform(-0.1, 0.1));
    for (int k = 0; k < 4; ++k) state_[k] = drawn[k];
    update_trig();
  }

  Step advance(int a) override {
    const double torque = AVAIL_TORQUE[a];
    double ns[4];
    rk4(state_, torque, cos_[1], sin_[1], ns);

    ns[0] = wrap(ns[0], -pi, pi);
    ns[1] = wrap(ns[1], -pi, pi);
    ns[2] = bound(ns[2], -MAX_VEL_1, MAX_VEL_1);
    ns[3] = bound(ns[3], -MAX_VEL_2, MAX_VEL_2);
    for (int k = 0; k < 4; ++k) state_[k] = ns[k];
    update_trig();

    Step out;
    out.terminated = terminal();
    out.reward = out.terminated ? 0.0 : -1.0;
    return out;
  }

 private:
  static constexpr double sq(double x) { return x * x; }

  // cos and sin of both angles of the current state, computed once per state: the observation,
  // _terminal's cos(theta1) and the next step's first _dsdt (cos and sin of theta2) use them.
  void update_trig() {
    for (int k = 0; k < 2; ++k) cos_[k] = std::cos(state_[k]), sin_[k] = std::sin(state_[k]);
  }

  bool terminal() const { return -cos_[0] - std::cos(state_[1] + state_[0]) > 1.0; }

  // _dsdt on the augmented state (s, a); the torque's own derivative is 0, so it stays `a`
  // through every RK4 stage and is passed alongside instead of as a fifth component.
  // cos_theta2 and sin_theta2 are cos(s[1]) and sin(s[1]).
  static void dsdt(const double* s, double a, double cos_theta2, double sin_theta2, double* ds) {
    constexpr double m1 = LINK_MASS_1;
    constexpr double m2 = LINK_MASS_2;
    constexpr double l1 = LINK_LENGTH_1;
    constexpr double lc1 = LINK_COM_POS_1;
    constexpr double lc2 = LINK_COM_POS_2;
    constexpr double I1 = LINK_MOI;
    constexpr double I2 = LINK_MOI;
    constexpr double g = 9.8;
    const double theta1 = s[0];
    const double theta2 = s[1];
    const double dtheta1 = s[2];
    const double dtheta2 = s[3];
    const double d1 = m1 * sq(lc1) + m2 * (sq(l1) + sq(lc2) + 2 * l1 * lc2 * cos_theta2) + I1 + I2;
    const double d2 = m2 * (sq(lc2) + l1 * lc2 * cos_theta2) + I2;
    const double phi2 = m2 * lc2 * g * std::cos(theta1 + theta2 - pi / 2.0);
    const double phi1 = -m2 * l1 * lc2 * sq(dtheta2) * sin_theta2 -
                        2 * m2 * l1 * lc2 * dtheta2 * dtheta1 * sin_theta2 +
                        (m1 * lc1 + m2 * l1) * g * std::cos(theta1 - pi / 2) + phi2;
    // "book" dynamics (the line consistent with the java implementation and the book)
    const double ddtheta2 = (a + d2 / d1 * phi1 - m2 * l1 * lc2 * sq(dtheta1) * sin_theta2 - phi2) /
                            (m2 * sq(lc2) + I2 - sq(d2) / d1);
    const double ddtheta1 = -(d2 * ddtheta2 + phi1) / d1;
    ds[0] = dtheta1;
    ds[1] = dtheta2;
    ds[2] = ddtheta1;
    ds[3] = ddtheta2;
  }

  static void dsdt(const double* s, double a, double* ds) { dsdt(s, a, std::cos(s[1]), std::sin(s[1]), ds); }

  // Gymnasium's rk4(derivs, y0, [0, dt]): a single classical Runge-Kutta step. cos_y1 and
  // sin_y1 are cos(y0[1]) and sin(y0[1]), already known.
  static void rk4(const double* y0, double a, double cos_y1, double sin_y1, double* yout) {
    constexpr double dt2 = dt / 2.0;
    double k1[4], k2[4], k3[4], k4[4], y[4];
    dsdt(y0, a, cos_y1, sin_y1, k1);
    for (int k = 0; k < 4; ++k) y[k] = y0[k] + dt2 * k1[k];
    dsdt(y, a, k2);
    for (int k = 0; k < 4; ++k) y[k] = y0[k] + dt2 * k2[k];
    dsdt(y, a, k3);
    for (int k = 0; k < 4; ++k) y[k] = y0[k] + dt * k3[k];
    dsdt(y, a, k4);
    for (int k = 0; k < 4; ++k) yout[k] = y0[k] + dt / 6.0 * (k1[k] + 2 * k2[k] + 2 * k3[k] + k4[k]);
  }

  double state_[4] = {0, 0, 0, 0};
  double cos_[2] = {1, 1}, sin_[2] = {0, 0};  // of state_[0] and state_[1]
};

}  // namespace micarl
