// Three MicaRL iterations of ours against the authors' code, stage by stage, on the same inputs.
//
// tests/data/authors-iteration/ was recorded by scripts/fixture/record_iteration.py from the
// authors' own run() (github.com/riccardodv/MirrorRL at commit 0034aa6, cascade_mirror_rl_fqi.py)
// with the transitions, the new blocks' initial weights and every epoch's minibatch order
// injected (scripts/fixture/README.md). Here our MicaRL gets the same inputs through its test
// hooks and every stage is compared: Q_{i-1} at (s, a) and (s', a'), the new units' scaled weights
// and bias, the targets, loss, block and delta head of every epoch, the merged Q and sum heads,
// the old and new policies' probabilities at the states, the KL and the entropy.
//
// Our deliberate differences from their code are set to theirs: the scaling states are the
// transitions' states s (--scale-states s), E is their epoch count (3 here), one environment;
// a fresh Adam every epoch is what both do. Their KL is averaged over the actions (and 1e-12 is
// added to both probability vectors): ours, summed over the actions, is divided by |A| to compare.
//
// Tolerance: every stage within 1e-5 x max(1, the stage's largest magnitude) of theirs. Both
// compute in float32, the sums in another order (torch's products and reductions, our Eigen
// products and kernels): a few units in the last place (float32: 6e-8 relative) per operation,
// about 1e-7 after three iterations (their own code in float64 is that close to their float32).
// On top of that our Adam's constants 1 - beta are computed in float from the float betas,
// torch's in double then rounded: (1 - beta2) is 1.3e-5 smaller relative, so our steps are about
// 6.5e-6 larger relative, and over 18 steps per iteration the weights and heads move by up to
// 2.6e-6. The second case removes that one difference (AdamSettings::one_minus_beta_in_double)
// and requires 1e-6: what is left is rounding. scripts/fixture/README.md has the numbers; the
// largest deviation per stage is printed with MICARL_FIXTURE_REPORT=1 (=2: every stage, epoch).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "micarl/micarl.hpp"

using namespace micarl;

namespace {

const char* const kFixture = "tests/data/authors-iteration/";
// Our code as it runs, and with Adam's 1 - beta rounded as torch rounds it (see above).
constexpr double kTolerance = 1e-5;
constexpr double kToleranceTorchAdam = 1e-6;
double tolerance = kTolerance;

using Record = std::map<std::string, Eigen::MatrixXd>;

// "@ NAME ROWS COLS" then ROWS lines of COLS numbers; '#' lines are comments.
Record read_record(const std::string& path) {
  std::ifstream in(path);
  REQUIRE_MESSAGE(in.good(), "cannot read " << path);
  Record out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream head(line);
    std::string at, name;
    Eigen::Index rows = 0, cols = 0;
    head >> at >> name >> rows >> cols;
    REQUIRE_MESSAGE((at == "@" && rows > 0 && cols > 0), "malformed header in " << path << ": " << line);
    Eigen::MatrixXd m(rows, cols);
    for (Eigen::Index r = 0; r < rows; ++r)
      for (Eigen::Index c = 0; c < cols; ++c) REQUIRE(static_cast<bool>(in >> m(r, c)));
    std::getline(in, line);  // the rest of the last row's line
    out[name] = m;
  }
  return out;
}

std::map<std::string, double> read_fixture_settings(const std::string& path) {
  std::ifstream in(path);
  REQUIRE_MESSAGE(in.good(), "cannot read " << path);
  std::map<std::string, double> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::string key;
    double value;
    if (s >> key >> value) out[key] = value;
  }
  return out;
}

const Eigen::MatrixXd& get(const Record& r, const std::string& name) {
  const auto it = r.find(name);
  REQUIRE_MESSAGE(it != r.end(), "the fixture has no " << name);
  return it->second;
}

// The largest deviation of each stage over the three iterations (absolute, and relative to the
// stage's largest magnitude in their numbers).
struct Deviation {
  double abs = 0, rel = 0, scale = 0;
  double abs_in[4] = {0, 0, 0, 0};  // per iteration (1-3)
  long count = 0;
};
std::map<std::string, Deviation> deviations;
std::vector<std::string> stage_order;

void compare(const std::string& stage, int iteration, const Eigen::MatrixXd& ours, const Eigen::MatrixXd& theirs) {
  CAPTURE(stage);
  CAPTURE(iteration);
  REQUIRE(ours.rows() == theirs.rows());
  REQUIRE(ours.cols() == theirs.cols());
  const double scale = theirs.cwiseAbs().maxCoeff();
  const double abs = (ours - theirs).cwiseAbs().maxCoeff();
  const double rel = abs / std::max(scale, 1e-30);
  CHECK(std::isfinite(abs));
  CHECK(abs <= tolerance * std::max(scale, 1.0));
  if (const char* report = std::getenv("MICARL_FIXTURE_REPORT"); report && std::string(report) == "2")
    std::printf("iteration %d %-40s %9.2e of %9.3g\n", iteration, stage.c_str(), abs, scale);
  if (!deviations.count(stage)) stage_order.push_back(stage);
  Deviation& d = deviations[stage];
  d.abs = std::max(d.abs, abs);
  if (iteration >= 1 && iteration <= 3) d.abs_in[iteration] = std::max(d.abs_in[iteration], abs);
  d.rel = std::max(d.rel, rel);
  d.scale = std::max(d.scale, scale);
  d.count += ours.size();
}

Eigen::MatrixXd scalar(double x) { return Eigen::MatrixXd::Constant(1, 1, x); }

void compare_with_the_authors(bool torch_adam_rounding) {
  deviations.clear();
  stage_order.clear();
  tolerance = torch_adam_rounding ? kToleranceTorchAdam : kTolerance;
  // MICARL_FIXTURE_DIR: another recording of the same inputs (e.g. their code in float64).
  const char* other = std::getenv("MICARL_FIXTURE_DIR");
  const std::string dir = other && *other ? std::string(other) + "/" : kFixture;
  auto set = read_fixture_settings(dir + "settings.txt");
  MicaRLSettings s;
  s.block_size = static_cast<int>(set.at("block_size"));
  s.eta = set.at("eta");
  s.epochs = static_cast<int>(set.at("epochs"));  // their whole-epoch count for the fixture's steps
  s.iterations = static_cast<int>(set.at("iterations"));
  s.samples = static_cast<int>(set.at("transitions"));
  s.batch = static_cast<int>(set.at("batch"));
  s.lr = set.at("lr");
  s.gamma = set.at("gamma");
  s.envs = 1;              // (not stepped: the transitions are given)
  s.scale_over_s = true;   // their scaling states: the transitions' states s (--scale-states s)
  s.activation = Activation::tanh;
  s.adam_one_minus_beta_in_double = torch_adam_rounding;
  MicaRL agent("CartPole-v1", s, 1);
  const int obs = agent.network().input_size(), actions = agent.network().action_count();
  REQUIRE(obs == static_cast<int>(set.at("obs")));
  REQUIRE(actions == static_cast<int>(set.at("actions")));
  const int n = s.block_size, N = s.samples;

  for (int i = 1; i <= s.iterations; ++i) {
    const Record f = read_record(dir + "iteration" + std::to_string(i) + ".txt");
    // The stored states: s of every transition (columns 0..N-1), then s' (N..2N-1).
    const Eigen::MatrixXd& states = get(f, "states");
    const Eigen::MatrixXd& next_states = get(f, "next_states");
    REQUIRE(states.rows() == N);
    Eigen::MatrixXf x(obs, 2 * N);
    x.leftCols(N) = states.transpose().cast<float>();
    x.rightCols(N) = next_states.transpose().cast<float>();
    Transitions t;
    for (int k = 0; k < N; ++k)
      t.add(k, static_cast<int>(get(f, "actions")(k, 0)), static_cast<float>(get(f, "rewards")(k, 0)), N + k,
            static_cast<int>(get(f, "next_actions")(k, 0)), get(f, "terminal")(k, 0) != 0);
    agent.set_iteration_data(x, t);

    // Q_{i-1} at (s, a) and (s', a').
    Eigen::MatrixXd q_sa(N, 1), q_next(N, 1);
    for (int k = 0; k < N; ++k) {
      q_sa(k, 0) = agent.old_q_values()(t.action[k], k);
      q_next(k, 0) = agent.old_q_values()(t.next_action[k], N + k);
    }
    compare("Q_{i-1}(s,a)", i, q_sa, get(f, "old_q_sa"));
    compare("Q_{i-1}(s',a')", i, q_next, get(f, "old_q_next"));

    // The new block: their unscaled initial weights (n x d, rows units), then both scalings.
    const int d = agent.network().feature_size();
    const Eigen::MatrixXd& w0 = get(f, "init_weight");
    REQUIRE(w0.rows() == n);
    REQUIRE(w0.cols() == d);
    agent.add_block(w0.transpose().cast<float>(), get(f, "init_bias").col(0).cast<float>());
    DeltaModel<float>& model = agent.delta_model();
    Eigen::VectorXf& theta = agent.delta_parameters();
    auto block_weights = [&] { return Eigen::MatrixXd(model.block_weights_t(theta.data()).topRows(d).transpose().cast<double>()); };
    auto block_bias = [&] { return Eigen::MatrixXd(model.block_bias(theta.data()).cast<double>()); };
    compare("scaled block weights", i, block_weights(), get(f, "scaled_weight"));
    compare("scaled block bias", i, block_bias(), get(f, "scaled_bias"));

    // Every epoch: targets, mean loss, block, delta head (their output layer: A x (d + n) over [phi_{i-1}; h_i]).
    const Eigen::MatrixXd& orders_in = get(f, "orders");
    REQUIRE(orders_in.rows() == s.epochs);
    std::vector<std::vector<int>> orders(s.epochs, std::vector<int>(N));
    for (int e = 0; e < s.epochs; ++e)
      for (int k = 0; k < N; ++k) orders[e][k] = static_cast<int>(orders_in(e, k));
    agent.set_minibatch_orders(orders);
    int epochs_seen = 0;
    agent.set_epoch_observer([&](int e, const Eigen::VectorXf& targets, double loss) {
      ++epochs_seen;
      const std::string tag = "_epoch" + std::to_string(e);
      if (const char* report = std::getenv("MICARL_FIXTURE_REPORT"); report && std::string(report) == "2")
        std::printf("epoch %d\n", e);
      compare("targets (every epoch)", i, targets.cast<double>(), get(f, "targets" + tag));
      compare("mean loss (every epoch)", i, scalar(loss), get(f, "loss" + tag));
      compare("block weights (every epoch)", i, block_weights(), get(f, "block_weight" + tag));
      compare("block bias (every epoch)", i, block_bias(), get(f, "block_bias" + tag));
      Eigen::MatrixXd delta_w(actions, d + n);
      delta_w.leftCols(d) = model.delta_old_t(theta.data()).topRows(d).transpose().cast<double>();
      delta_w.rightCols(n) = model.delta_new(theta.data()).cast<double>();
      compare("delta head weights (every epoch)", i, delta_w, get(f, "delta_weight" + tag));
      compare("delta head bias (every epoch)", i, model.delta_bias(theta.data()).cast<double>(), get(f, "delta_bias" + tag));
    });
    const double loss = agent.fit_delta();
    CHECK(epochs_seen == s.epochs);
    compare("last epoch's loss (logged)", i, scalar(loss), get(f, "loss"));

    // Merge and the new policy's statistics over the transitions' states.
    IterationResult r;
    Eigen::MatrixXf log_old, log_new;
    agent.finish_iteration(r, &log_old, &log_new);
    REQUIRE(agent.network().blocks() == i);
    compare("Q head weights", i, agent.network().q_weights().cast<double>(), get(f, "q_weight"));
    compare("Q head bias", i, agent.network().q_bias().cast<double>(), get(f, "q_bias"));
    compare("sum head weights", i, agent.network().sum_weights().cast<double>(), get(f, "sum_weight"));
    compare("sum head bias", i, agent.network().sum_bias().cast<double>(), get(f, "sum_bias"));
    compare("pi_i(a|s)", i, log_old.array().exp().matrix().transpose().cast<double>(), get(f, "old_probs"));
    compare("pi_{i+1}(a|s)", i, log_new.array().exp().matrix().transpose().cast<double>(), get(f, "new_probs"));
    // The same policy from the merged network (features recomputed through the frozen blocks).
    Eigen::MatrixXf log_merged(actions, N);
    agent.log_policy(x.leftCols(N), log_merged);
    compare("pi_{i+1}(a|s) from the merged network", i, log_merged.array().exp().matrix().transpose().cast<double>(),
            get(f, "new_probs"));
    compare("KL(pi_{i+1} || pi_i) / |A|", i, scalar(r.kl / actions), get(f, "kl"));
    compare("normalised entropy", i, scalar(r.entropy), get(f, "entropy"));
  }

  if (const char* report = std::getenv("MICARL_FIXTURE_REPORT"); report && *report) {
    std::printf("%s\n", torch_adam_rounding ? "Adam's 1 - beta rounded as torch rounds it:" : "our code as it runs:");
    std::printf("%-40s %9s %9s %9s %9s %9s %9s %6s\n", "stage", "max|diff|", "iter 1", "iter 2", "iter 3", "relative",
                "max|thrs|", "values");
    for (const auto& stage : stage_order) {
      const Deviation& d = deviations[stage];
      std::printf("%-40s %9.2e %9.2e %9.2e %9.2e %9.2e %9.3g %6ld\n", stage.c_str(), d.abs, d.abs_in[1], d.abs_in[2],
                  d.abs_in[3], d.rel, d.scale, d.count);
    }
  }
}

}  // namespace

TEST_CASE("three iterations match the authors' code stage by stage (tests/data/authors-iteration)") {
  compare_with_the_authors(false);
}

TEST_CASE("with Adam's 1 - beta rounded as torch rounds it, every stage agrees to the products' rounding") {
  // The one difference beyond rounding: with it removed, 10 times closer (kToleranceTorchAdam).
  compare_with_the_authors(true);
}
