// MountainCar-v0, as in Gymnasium's classic_control/mountain_car.py (discrete actions).
//
// Action 0 pushes left, 1 does nothing, 2 pushes right. Reward -1 per step; the episode
// terminates at the goal (position >= 0.5 with velocity >= 0) and is truncated at 200 steps.
#pragma once
#include <cmath>

#include "environment.hpp"

namespace micarl {

class MountainCar final : public Environment {
 public:
  static constexpr double min_position = -1.2;
  static constexpr double max_position = 0.6;
  static constexpr double max_speed = 0.07;
  static constexpr double goal_position = 0.5;
  static constexpr double goal_velocity = 0;
  static constexpr double force = 0.001;
  static constexpr double gravity = 0.0025;

  const char* id() const override { return "MountainCar-v0"; }
  int observation_size() const override { return 2; }
  int action_count() const override { return 3; }
  int state_size() const override { return 2; }
  int max_episode_steps() const override { return 200; }
  double max_abs_reward() const override { return 1.0; }

  void observe(float* o) const override {
    o[0] = static_cast<float>(state_[0]);
    o[1] = static_cast<float>(state_[1]);
  }
  void set_state(const double* s) override { state_[0] = s[0], state_[1] = s[1]; }
  void get_state(double* s) const override { s[0] = state_[0], s[1] = state_[1]; }

  static double clip(double x, double low, double high) {
    const double lower = x < low ? low : x;
    return lower > high ? high : lower;
  }

 protected:
  // position ~ U(-0.6, -0.4), velocity 0.
  void draw_initial_state(Rng& rng) override {
    state_[0] = rng.uniform(-0.6, -0.4);
    state_[1] = 0;
  }

  Step advance(int action) override {
    double position = state_[0], velocity = state_[1];
    velocity += (action - 1) * force + std::cos(3 * position) * (-gravity);
    velocity = clip(velocity, -max_speed, max_speed);
    position += velocity;
    position = clip(position, min_position, max_position);
    if (position == min_position && velocity < 0) velocity = 0;
    state_[0] = position, state_[1] = velocity;

    Step out;
    out.terminated = position >= goal_position && velocity >= goal_velocity;
    out.reward = -1.0;
    return out;
  }

 private:
  double state_[2] = {0, 0};
};

}  // namespace micarl
