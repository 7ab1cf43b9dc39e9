// The environment interface shared by the four classic-control tasks.
//
// Semantics follow Gymnasium: the internal state is float64, observations are float32, and an
// episode ends either by termination (a terminal state of the MDP: no bootstrap) or by
// truncation at the time limit (TimeLimit wrapper: the next state still has a value).
#pragma once
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/rng.hpp"

namespace micarl {

struct Step {
  double reward = 0;
  bool terminated = false;  // the MDP reached a terminal state
  bool truncated = false;   // the time limit was hit (Gymnasium's TimeLimit)
  bool done() const { return terminated || truncated; }
};

class Environment {
 public:
  virtual ~Environment() = default;

  virtual const char* id() const = 0;
  virtual int observation_size() const = 0;
  virtual int action_count() const = 0;
  virtual int state_size() const = 0;
  virtual int max_episode_steps() const = 0;
  // The largest |reward| of one step (bounds |Q| <= max_abs_reward / (1 - gamma)).
  virtual double max_abs_reward() const = 0;

  // Draws a new initial state from the task's reset distribution; the step counter restarts.
  void reset(Rng& rng) {
    draw_initial_state(rng);
    elapsed_steps_ = 0;
  }

  // Applies one action (0 .. action_count()-1) and counts the step for the time limit.
  Step step(int action) {
    if (action < 0 || action >= action_count())
      throw std::out_of_range(std::string(id()) + ": action " + std::to_string(action) +
                              " is outside 0.." + std::to_string(action_count() - 1));
    Step result = advance(action);
    result.truncated = ++elapsed_steps_ >= max_episode_steps();
    return result;
  }

  // The float32 observation of the current state, observation_size() values.
  virtual void observe(float* observation) const = 0;

  // Direct access to the float64 internal state, state_size() values (for replays and tests).
  virtual void set_state(const double* state) = 0;
  virtual void get_state(double* state) const = 0;

  int elapsed_steps() const { return elapsed_steps_; }
  void set_elapsed_steps(int steps) { elapsed_steps_ = steps; }

 protected:
  virtual void draw_initial_state(Rng& rng) = 0;
  virtual Step advance(int action) = 0;  // the dynamics; reward and terminated only

 private:
  int elapsed_steps_ = 0;
};

// The ids this package knows, in the paper's order.
const std::vector<std::string>& environment_ids();

// A new environment by Gymnasium id; throws std::invalid_argument naming the id and the known ones.
std::unique_ptr<Environment> make_environment(const std::string& id);

}  // namespace micarl
