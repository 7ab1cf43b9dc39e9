// The four environments: registry, reset distributions, determinism, action checks, time limits,
// the edge cases of each step function, the NumPy scalar helpers, and EnvironmentBatch.
// (Agreement with Gymnasium's own trajectories is tests/test_replay.cpp.)
#include <doctest/doctest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <string>
#include <vector>

#include "acrobot.hpp"
#include "cartpole.hpp"
#include "environment_batch.hpp"
#include "mountain_car.hpp"
#include "numpy_scalar.hpp"
#include "pendulum.hpp"

using namespace micarl;

namespace {

std::vector<double> state_of(const Environment& env) {
  std::vector<double> s(env.state_size());
  env.get_state(s.data());
  return s;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// The bytes of every state of `episodes` episodes with random actions, all from one seed.
std::vector<double> trajectory(const std::string& id, std::uint64_t seed, int episodes) {
  auto env = make_environment(id);
  Rng rng(seed);
  std::vector<double> all;
  for (int e = 0; e < episodes; ++e) {
    env->reset(rng);
    for (bool done = false; !done;) {
      const auto s = state_of(*env);
      all.insert(all.end(), s.begin(), s.end());
      done = env->step(rng.uniform_int(env->action_count())).done();
    }
  }
  return all;
}

}  // namespace

TEST_SUITE("environments") {

TEST_CASE("the registry lists the four tasks in the paper's order with Gymnasium's sizes") {
  const std::vector<std::string> expected = {"CartPole-v1", "Acrobot-v1", "Pendulum-v1", "MountainCar-v0"};
  CHECK(environment_ids() == expected);
  struct Sizes {
    int observations, actions, state, limit;
  };
  const Sizes sizes[] = {{4, 2, 4, 500}, {6, 3, 4, 500}, {3, 3, 2, 200}, {2, 3, 2, 200}};
  for (std::size_t k = 0; k < expected.size(); ++k) {
    CAPTURE(expected[k]);
    auto env = make_environment(expected[k]);
    CHECK(std::string(env->id()) == expected[k]);
    CHECK(env->observation_size() == sizes[k].observations);
    CHECK(env->action_count() == sizes[k].actions);
    CHECK(env->state_size() == sizes[k].state);
    CHECK(env->max_episode_steps() == sizes[k].limit);
  }
}

TEST_CASE("an unknown environment id is an error naming it and the known ids") {
  try {
    make_environment("LunarLander-v2");
    FAIL("no exception");
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    CHECK(message.find("LunarLander-v2") != std::string::npos);
    CHECK(message.find("MountainCar-v0") != std::string::npos);
  }
}

TEST_CASE("resets stay in Gymnasium's ranges and cover them") {
  struct Range {
    const char* id;
    std::vector<double> low, high;
  };
  const float a = 0.1f;  // Acrobot rounds U(-0.1, 0.1) to float32, so 0.1f (> 0.1) can occur
  const Range ranges[] = {
      {"CartPole-v1", {-0.05, -0.05, -0.05, -0.05}, {0.05, 0.05, 0.05, 0.05}},
      {"Acrobot-v1", {-a, -a, -a, -a}, {a, a, a, a}},
      {"Pendulum-v1", {-M_PI, -1.0}, {M_PI, 1.0}},
      {"MountainCar-v0", {-0.6, 0.0}, {-0.4, 0.0}},
  };
  for (const Range& range : ranges) {
    CAPTURE(range.id);
    auto env = make_environment(range.id);
    Rng rng(2024);
    const int S = env->state_size();
    std::vector<double> lowest(S, INFINITY), highest(S, -INFINITY);
    for (int n = 0; n < 20000; ++n) {
      env->step(0);  // the reset must restart the step counter
      env->reset(rng);
      REQUIRE(env->elapsed_steps() == 0);
      const auto s = state_of(*env);
      for (int k = 0; k < S; ++k) {
        REQUIRE(s[k] >= range.low[k]);
        REQUIRE(s[k] <= range.high[k]);
        lowest[k] = std::min(lowest[k], s[k]);
        highest[k] = std::max(highest[k], s[k]);
        if (std::string(range.id) == "Acrobot-v1") REQUIRE(static_cast<double>(static_cast<float>(s[k])) == s[k]);
      }
    }
    for (int k = 0; k < S; ++k) {  // 20 000 uniform draws come within 0.1% of both ends
      const double width = range.high[k] - range.low[k];
      CHECK(lowest[k] <= range.low[k] + 0.001 * width);
      CHECK(highest[k] >= range.high[k] - 0.001 * width);
    }
  }
}

TEST_CASE("the same seed gives the same episodes, bit for bit; another seed does not") {
  for (const std::string& id : environment_ids()) {
    CAPTURE(id);
    const auto first = trajectory(id, 7, 3), again = trajectory(id, 7, 3), other = trajectory(id, 8, 3);
    CHECK(same_bits(first, again));
    CHECK_FALSE(same_bits(first, other));
  }
}

TEST_CASE("an action outside 0..action_count()-1 throws, naming the task and the range") {
  for (const std::string& id : environment_ids()) {
    CAPTURE(id);
    auto env = make_environment(id);
    Rng rng(1);
    env->reset(rng);
    const auto before = state_of(*env);
    for (int bad : {-1, env->action_count()}) {
      try {
        env->step(bad);
        FAIL("no exception for action " << bad);
      } catch (const std::out_of_range& e) {
        const std::string message = e.what();
        CHECK(message.find(id) != std::string::npos);
        CHECK(message.find("action " + std::to_string(bad)) != std::string::npos);
        CHECK(message.find("0.." + std::to_string(env->action_count() - 1)) != std::string::npos);
      }
    }
    CHECK(same_bits(state_of(*env), before));  // a refused action changes nothing
    CHECK(env->elapsed_steps() == 0);
  }
}

TEST_CASE("the time limit truncates exactly at max_episode_steps, and terminated stays separate") {
  Rng rng(3);
  Pendulum pendulum;  // never terminates
  pendulum.reset(rng);
  for (int t = 1; t <= 200; ++t) {
    const Step s = pendulum.step(t % 3);
    REQUIRE_FALSE(s.terminated);
    REQUIRE(s.truncated == (t == 200));
  }
  MountainCar car;  // doing nothing never reaches the goal
  car.reset(rng);
  for (int t = 1; t <= 200; ++t) {
    const Step s = car.step(1);
    REQUIRE(s.reward == -1.0);
    REQUIRE_FALSE(s.terminated);
    REQUIRE(s.truncated == (t == 200));
  }
}

TEST_CASE("CartPole: Euler step, reward 1 also on the terminal step, termination thresholds") {
  CartPole env;
  const double upright[4] = {0, 0, 0, 0};
  env.set_state(upright);
  Step s = env.step(1);  // push right: only the velocities change in the first Euler step
  auto st = state_of(env);
  CHECK(st[0] == 0.0);
  CHECK(st[2] == 0.0);
  CHECK(st[1] > 0);
  CHECK(st[3] < 0);
  CHECK(s.reward == 1.0);
  CHECK_FALSE(s.terminated);

  const double falling[4] = {0, 0, CartPole::theta_threshold_radians - 1e-4, 1.0};
  env.set_state(falling);
  s = env.step(0);
  CHECK(s.terminated);
  CHECK(s.reward == 1.0);
  const double off_track[4] = {-2.4, -1.0, 0, 0};
  env.set_state(off_track);
  CHECK(env.step(1).terminated);
}

TEST_CASE("Acrobot: wrap, bound, the terminal reward 0 and the observation") {
  CHECK(Acrobot::wrap(4.0, -M_PI, M_PI) == 4.0 - 2 * M_PI);
  CHECK(Acrobot::wrap(-7.0, -M_PI, M_PI) == -7.0 + 2 * M_PI);
  CHECK(Acrobot::wrap(-10.0, -M_PI, M_PI) == -10.0 + 2 * M_PI + 2 * M_PI);
  CHECK(Acrobot::wrap(1.0, -M_PI, M_PI) == 1.0);
  CHECK(Acrobot::bound(50.0, -Acrobot::MAX_VEL_2, Acrobot::MAX_VEL_2) == 9 * M_PI);
  CHECK(Acrobot::bound(-50.0, -Acrobot::MAX_VEL_1, Acrobot::MAX_VEL_1) == -4 * M_PI);

  Acrobot env;
  const double hanging[4] = {0, 0, 0, 0};
  env.set_state(hanging);
  Step s = env.step(1);  // no torque, at rest at the bottom: stays there, up to the 6e-17
  for (double v : state_of(env)) CHECK(std::fabs(v) < 1e-15);  // of Gymnasium's cos(0 - pi/2)
  CHECK(s.reward == -1.0);
  CHECK_FALSE(s.terminated);

  const double up[4] = {M_PI, 0, 0, 0};  // both links pointing up: terminal after any step
  env.set_state(up);
  s = env.step(2);
  CHECK(s.terminated);
  CHECK(s.reward == 0.0);
  const auto st = state_of(env);
  CHECK(st[0] >= -M_PI);
  CHECK(st[0] <= M_PI);

  const double some[4] = {0.3, -1.2, 2.5, -7.0};
  env.set_state(some);
  float o[6];
  env.observe(o);
  CHECK(o[0] == static_cast<float>(std::cos(0.3)));
  CHECK(o[1] == static_cast<float>(std::sin(0.3)));
  CHECK(o[2] == static_cast<float>(std::cos(-1.2)));
  CHECK(o[3] == static_cast<float>(std::sin(-1.2)));
  CHECK(o[4] == 2.5f);
  CHECK(o[5] == -7.0f);
}

TEST_CASE("Acrobot: the torque drives the second joint, the first joint feels the reaction") {
  Acrobot plus, minus;
  const double hanging[4] = {0, 0, 0, 0};
  plus.set_state(hanging);
  minus.set_state(hanging);
  plus.step(2);
  minus.step(0);
  const auto p = state_of(plus), m = state_of(minus);
  CHECK(p[3] > 0);
  CHECK(p[2] < 0);
  for (int k = 0; k < 4; ++k) {  // the dynamics are odd in (state, torque), up to cos(-pi/2) != 0
    CHECK(p[k] != 0);
    CHECK(p[k] == doctest::Approx(-m[k]).epsilon(1e-12));
  }
}

TEST_CASE("Pendulum: reward on the state before the step, speed clipped before th moves") {
  Pendulum env;
  const double top[2] = {0, 0};
  env.set_state(top);
  Step s = env.step(1);  // torque 0 at the top, at rest: reward 0, state unchanged
  CHECK(s.reward == 0.0);
  CHECK(state_of(env) == std::vector<double>{0, 0});
  CHECK_FALSE(s.terminated);

  const double side[2] = {M_PI / 2, 1.0};
  env.set_state(side);
  s = env.step(2);  // torque +2
  const double an = Pendulum::angle_normalize(M_PI / 2);
  CHECK(s.reward == doctest::Approx(-(an * an + 0.1 + 0.001 * 4)).epsilon(1e-15));

  const double fast[2] = {1.0, 7.99};
  env.set_state(fast);
  env.step(2);
  const auto st = state_of(env);
  CHECK(st[1] == Pendulum::max_speed);
  CHECK(st[0] == 1.0 + 8.0 * Pendulum::dt);

  CHECK(Pendulum::angle_normalize(3 * M_PI + 0.5) == doctest::Approx(-M_PI + 0.5));
  CHECK(Pendulum::angle_normalize(-20.0) == doctest::Approx(-20.0 + 3 * 2 * M_PI));
  const double spun[2] = {50.0, 0};  // th is not wrapped in the state
  env.set_state(spun);
  env.step(1);
  CHECK(state_of(env)[0] > 49.0);
  float o[3];
  env.observe(o);
  CHECK(o[0] == static_cast<float>(std::cos(state_of(env)[0])));
}

TEST_CASE("MountainCar: the left wall stops the car, the goal terminates, speed is clipped") {
  MountainCar env;
  const double at_wall[2] = {-1.19, -0.07};
  env.set_state(at_wall);
  env.step(0);
  CHECK(state_of(env) == std::vector<double>{MountainCar::min_position, 0.0});

  const double near_goal[2] = {0.49, 0.05};
  env.set_state(near_goal);
  Step s = env.step(2);
  CHECK(s.terminated);
  CHECK(s.reward == -1.0);

  const double backwards[2] = {0.52, -0.01};  // past the goal but moving back: not terminal
  env.set_state(backwards);
  CHECK_FALSE(env.step(0).terminated);

  const double fastest[2] = {-0.5, 0.07};
  env.set_state(fastest);
  env.step(2);
  CHECK(state_of(env)[1] == MountainCar::max_speed);
}

TEST_CASE("numpy::power2 is glibc's pow(x, 2) bit for bit, and differs from x*x where pow does") {
  Rng rng(11);
  static volatile double two = 2.0;
  long differs_from_square = 0;
  for (int n = 0; n < 2000000; ++n) {
    const double x = rng.uniform(-1, 1) * std::ldexp(1.0, rng.uniform_int(80) - 40);
    const double expected = std::pow(x, two), got = numpy::power2(x);
    REQUIRE(std::memcmp(&expected, &got, sizeof got) == 0);
    differs_from_square += got != x * x;
  }
  CHECK(differs_from_square > 100);  // about 1 in 1 200: the distinction is real
  for (double x : {0.0, -0.0, 1.0, -1.0, 0.5, 1e-200, 1e200, 3.0e-162, HUGE_VAL, -HUGE_VAL}) {
    CAPTURE(x);
    CHECK(numpy::power2(x) == std::pow(x, two));
  }
  CHECK(std::isnan(numpy::power2(NAN)));
}

TEST_CASE("numpy::remainder is Python's floored modulo") {
  auto reference = [](double a, double b) {
    double m = std::fmod(a, b);
    if (m != 0) {
      if ((b < 0) != (m < 0)) m += b;
    } else {
      m = std::copysign(0.0, b);
    }
    return m;
  };
  Rng rng(5);
  const double period = 2 * M_PI;
  for (int n = 0; n < 200000; ++n) {
    const double a = rng.uniform(-40, 40);
    const double expected = reference(a, period), got = numpy::remainder(a, period);
    REQUIRE(std::memcmp(&expected, &got, sizeof got) == 0);
  }
  CHECK(numpy::remainder(-1.0, 3.0) == 2.0);
  CHECK(numpy::remainder(7.0, 3.0) == 1.0);
  CHECK(numpy::remainder(1.0, -3.0) == -2.0);
  CHECK_FALSE(std::signbit(numpy::remainder(-0.0, period)));
  CHECK_FALSE(std::signbit(numpy::remainder(period, period)));
  CHECK(std::signbit(numpy::remainder(3.0, -3.0)));
}

TEST_CASE("EnvironmentBatch: copies start apart, observe fills columns, step steps each copy") {
  Rng rng(99);
  const int K = 6;
  EnvironmentBatch batch("Acrobot-v1", K, rng);
  REQUIRE(batch.size() == K);
  CHECK(batch.observation_size() == 6);
  CHECK(batch.action_count() == 3);
  std::vector<std::vector<double>> initial;
  for (int k = 0; k < K; ++k) initial.push_back(state_of(batch.copy(k)));
  for (int i = 0; i < K; ++i)
    for (int j = i + 1; j < K; ++j) CHECK_FALSE(same_bits(initial[i], initial[j]));

  Eigen::MatrixXf observations(6, K);
  batch.observe(observations);
  for (int k = 0; k < K; ++k) {
    float o[6];
    batch.copy(k).observe(o);
    for (int r = 0; r < 6; ++r) CHECK(observations(r, k) == o[r]);
  }

  const int actions[K] = {0, 1, 2, 2, 1, 0};
  Step results[K];
  batch.step(actions, results);
  for (int k = 0; k < K; ++k) {
    Acrobot alone;  // the same start and action, stepped on its own
    alone.set_state(initial[k].data());
    const Step expected = alone.step(actions[k]);
    CHECK(same_bits(state_of(batch.copy(k)), state_of(alone)));
    CHECK(results[k].reward == expected.reward);
    CHECK(batch.copy(k).elapsed_steps() == 1);
  }

  const auto before = state_of(batch.copy(2));
  batch.reset(2);
  CHECK_FALSE(same_bits(state_of(batch.copy(2)), before));
  CHECK(batch.copy(2).elapsed_steps() == 0);
  CHECK(batch.copy(3).elapsed_steps() == 1);  // only copy 2 was reset

  CHECK_THROWS_AS(EnvironmentBatch("CartPole-v1", 0, rng), std::invalid_argument);
  CHECK_THROWS_AS(EnvironmentBatch("Nope-v0", 2, rng), std::invalid_argument);
}

}  // TEST_SUITE
