// MicaRL, the paper's algorithm (Alg. 1, Sec. 3; every detail the paper leaves out, with its source: paper/settings.md).
// Equations are numbered as the paper's source numbers them: Eq. 1 the KL-regularised update,
// Eq. 2 the policy, Eq. 3 the target, Eq. 4 the loss.
//
// Policy iteration with the Boltzmann policy pi_i(a|s) ∝ exp(eta * sum_{k<i} Q_k(s,a)) (Eq. 1-2),
// where the sum of all past Q-functions is the sum head of one cascade network that grows by n
// frozen units per iteration. One iteration, as the paper's pseudo-code reads:
//   collect_transitions()  NB_SAMP transitions (s, a, r, s', a') following pi_i
//   add_block()            n new units, initialised on this iteration's states
//   fit_delta()            E epochs of fitted-Q: targets of Eq. 3, one SGD (Adam) pass on the loss of Eq. 4
//   merge()                Q_i = Q_{i-1} + delta^E; the sum head adds Q_i (Eq. 2)
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "optim/adam.hpp"
#include "micarl/bf16.hpp"
#include "micarl/cascade_q_network.hpp"
#include "micarl/delta_model.hpp"
#include "micarl/delta_products.hpp"
#include "environment_batch.hpp"
#include "common/episode_returns.hpp"
#include "micarl/feature_store.hpp"
#include "common/rng.hpp"

namespace micarl {

class CheckpointWriter;
class CheckpointReader;

struct MicaRLSettings {
  int block_size = 10;       // n, units added per iteration
  double eta = 0.1;          // inverse temperature of the Boltzmann policy
  int epochs = 64;           // E
  int iterations = 100;      // NB_ITER
  int samples = 10000;       // NB_SAMP, transitions per iteration
  int batch = 64;            // minibatch size (the last incomplete minibatch is dropped)
  double lr = 1e-3;          // Adam learning rate (betas 0.9, 0.999, eps 1e-8)
  double gamma = 0.99;       // discount
  Activation activation = Activation::tanh;
  int envs = 16;             // K environment copies stepped together (1: the paper's sampling)
  bool bf16 = false;         // --precision bf16: training's products on bf16 inputs (float sums)
  // --scale-states: the states over which a new unit's scale and bias are computed (add_block):
  // false, every stored state of the iteration (s, the last s' of each copy and reset states);
  // true, the transitions' states s only (the authors' code).
  bool scale_over_s = false;
  // --fan-in m: a new block reads the inputs and the m most recent hidden units only (the variant
  // Sec. 4 announces, the authors' `nb_inputs` = d + m); kAllUnits, every unit (the paper's cascade).
  int fan_in = CascadeQNetwork::kAllUnits;
  // Tests only (no option): Adam's 1 - beta rounded as torch.optim.Adam rounds it (AdamSettings).
  bool adam_one_minus_beta_in_double = false;
};

// The iteration's transitions (s, a, r, s', a', terminated). States are column indices into the
// iteration's feature store, so that s' of one step and s of the next are the same column.
struct Transitions {
  std::vector<int> state, action, next_state, next_action;
  std::vector<float> reward;
  std::vector<unsigned char> terminated;  // 1: no bootstrap (a time-limit truncation is 0)

  int size() const { return static_cast<int>(state.size()); }
  void clear();
  void add(int s, int a, float r, int s_next, int a_next, bool term);
};

// Eq. 3 for every transition: T = r + gamma (1 - terminated) (Q_{i-1} + delta)(s', a') - Q_{i-1}(s, a),
// from Q_{i-1} and delta at every stored state (A x states).
void compute_targets(const Transitions& t, const Eigen::Ref<const Eigen::MatrixXf>& q_old,
                     const Eigen::Ref<const Eigen::MatrixXf>& delta, float gamma, float* targets);

struct IterationResult {
  long steps = 0;      // environment steps so far
  double reward = 0;   // mean return of the last 20 completed training episodes (pi_i's rollouts)
  double loss = 0;     // mean minibatch loss of the last epoch
  double entropy = 0;  // mean normalised entropy of pi_{i+1} over the iteration's states
  double kl = 0;       // mean KL(pi_{i+1} || pi_i) over the iteration's states
  int hidden = 0;      // hidden units after the iteration
};

class MicaRL {
 public:
  MicaRL(const std::string& env_id, const MicaRLSettings& settings, std::uint64_t seed);

  // One iteration of Alg. 1: the four steps below, then the statistics of the new policy.
  IterationResult iterate();

  // --- The steps of an iteration, in order (public for the tests and the bench) ---
  // Alg. 1 "Collect NB_SAMP transitions following pi_i" (Eq. 2): phi_{i-1} of every visited state is
  // computed for the action choice and kept (state_features()), with Q_{i-1} at every state.
  void collect_transitions();
  // Alg. 1 "Add n neurons": the new block's initial weights (paper/settings.md, section 2) and a zero delta head.
  void add_block();
  // Alg. 1 inner loop: E epochs of targets (Eq. 3) and one SGD pass (Eq. 4); returns the mean
  // minibatch loss of the last epoch.
  double fit_delta();
  // Alg. 1 last line: the trained block joins the network frozen, Q head += delta, sum head += Q (Eq. 2).
  void merge();
  // iterate()'s end, after fit_delta(): delta^E at every state, merge(), and into `out` the new
  // policy's entropy and KL over the transitions' states s (and steps, hidden); log pi_i and
  // log pi_{i+1} there (A x transitions) into the optional outputs.
  void finish_iteration(IterationResult& out, Eigen::MatrixXf* log_old = nullptr, Eigen::MatrixXf* log_new = nullptr);

  // --- Test hooks (tests/test_authors_iteration.cpp: an iteration on the inputs the authors'
  // code was given). None is used by train or saved in a checkpoint. ---
  // Instead of collect_transitions(): the iteration's states (input_size x m, one column per
  // stored state, in store order) and its transitions over those columns; phi_{i-1}, the sum head
  // and Q_{i-1} at them are computed as collect_transitions() computes them.
  void set_iteration_data(const Eigen::Ref<const Eigen::MatrixXf>& states, const Transitions& transitions);
  // add_block() with the block's initial weights given (transposed: feature_size x n, one column
  // per unit; and the bias) instead of drawn; the same scaling follows.
  void add_block(const Eigen::Ref<const Eigen::MatrixXf>& initial_weights_t, const Eigen::Ref<const Eigen::VectorXf>& initial_bias);
  // fit_delta()'s minibatch order of epoch e is orders[e-1] (a permutation of the transitions)
  // instead of the shuffle; empty (the default): the shuffle.
  void set_minibatch_orders(std::vector<std::vector<int>> orders);
  // Called at the end of each epoch of fit_delta() with the epoch (1-based), that epoch's
  // targets and its mean minibatch loss; delta_parameters() are then the epoch's result.
  void set_epoch_observer(std::function<void(int, const Eigen::VectorXf&, double)> observer);

  // --- State ---
  const MicaRLSettings& settings() const { return settings_; }
  const CascadeQNetwork& network() const { return network_; }
  CascadeQNetwork& mutable_network() { return network_; }  // for the bench (random deep networks)
  EnvironmentBatch& environments() { return envs_; }       // the training copies (for the tests)
  int iteration() const { return iteration_; }  // completed iterations
  long steps() const { return steps_; }
  double mean_training_return() const { return returns_.mean(); }
  // A new random stream from the run's seed, independent of the training streams (evaluation).
  Rng split_rng();

  // Checkpoints (src/micarl/micarl_checkpoint.cpp): everything the next iterations depend on, saved
  // between two iterations (random streams, environment copies, network, returns, the actions
  // already drawn); load() restores it into an agent just constructed with the same settings.
  void save(CheckpointWriter& out) const;
  void load(CheckpointReader& in);

  // The current iteration's data: transitions, phi_{i-1} of its states (one column per state,
  // feature_size rows then zero rows up to a multiple of 16: the store's layout, so that the
  // training kernels run on whole SIMD packets), Q_{i-1} at those states (A x state_count()).
  const Transitions& transitions() const { return transitions_; }
  int state_count() const { return state_count_; }
  Eigen::Map<const Eigen::MatrixXf> state_features() const { return store_.first(state_count_); }
  Eigen::Ref<const Eigen::MatrixXf> old_q_values() const { return q_old_.leftCols(state_count_); }

  // The trainable parameters of the current iteration (DeltaModel layout).
  DeltaModel<float>& delta_model() { return model_; }
  Eigen::VectorXf& delta_parameters() { return theta_; }
  // delta at every stored state (A x state_count()) for the current parameters.
  void delta_values(Eigen::Ref<Eigen::MatrixXf> out);
  // Eq. 3 for the current parameters.
  void targets(Eigen::VectorXf& out);

  // Samples actions of the current policy at observations (obs_size x m) with `rng`.
  void act(const Eigen::Ref<const Eigen::MatrixXf>& observations, int* actions, Rng& rng) const;
  // log pi(.|s) of the current policy (A x m) at observations.
  void log_policy(const Eigen::Ref<const Eigen::MatrixXf>& observations, Eigen::Ref<Eigen::MatrixXf> out) const;

 private:
  int sample(const float* sum_head, Rng& rng) const;  // a ~ softmax(eta * sum head)
  // Q_{i-1} at every stored state and at each transition's (s, a), (s', a'): collection's end.
  void old_q_at_states();
  // add_block()'s parts: a fresh trainable part (zero), then the initial weights' scaling.
  void start_block();
  void scale_block();
  // u = X^T W_b at the columns `states` of the store (all stored states when null): the new
  // block's pre-activations before its bias, over the rows it reads (states x n).
  Eigen::MatrixXf block_pre_activations(const std::vector<int>* states) const;
  // phi_{i-1} and the sum head of the states in columns [first, first+count), freshly observed.
  void complete_columns(int first, int count);
  // Room in the store for `columns` states (the sum head's columns follow it).
  void ensure_capacity(int columns);

  MicaRLSettings settings_;
  std::string env_id_;
  Rng rng_, action_rng_, init_rng_, shuffle_rng_;
  EnvironmentBatch envs_;
  CascadeQNetwork network_;
  EpisodeReturns returns_;
  int iteration_ = 0;
  long steps_ = 0;

  // Collection: per copy the column of its current state, the action already drawn there, and
  // whether its episode has just ended (it starts a new one in the next round).
  std::vector<int> current_, pending_;
  std::vector<char> ended_;
  bool has_pending_ = false;

  // This iteration's data.
  Transitions transitions_;
  int state_count_ = 0;
  FeatureStore store_;        // phi_{i-1} at every state, one column each (and its bf16 copy)
  Eigen::MatrixXf sum_old_;   // sum head (pi_i's logits / eta) at every state
  Eigen::MatrixXf q_old_;     // Q_{i-1} at every state
  Eigen::MatrixXf delta_;     // delta at every state (refreshed for each epoch's targets)
  Eigen::VectorXf q_sa_, q_next_;  // Q_{i-1}(s, a), Q_{i-1}(s', a') per transition

  // Training.
  DeltaModel<float> model_;
  Eigen::VectorXf theta_, grad_, targets_;
  Adam adam_;
  std::vector<int> order_, batch_actions_;
  std::vector<int> batch_states_;  // a minibatch's stored states
  Eigen::VectorXf batch_targets_;
  // Test hooks (set_minibatch_orders, set_epoch_observer).
  std::vector<std::vector<int>> fixed_orders_;
  std::function<void(int, const Eigen::VectorXf&, double)> epoch_observer_;

  DeltaProducts products_;  // which code computes the products (reference, fused or bf16): one choice
};

}  // namespace micarl
