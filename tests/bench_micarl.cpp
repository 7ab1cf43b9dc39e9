// MicaRL's speed (one thread): the machine's yardstick, the training's arithmetic rate at the
// paper's largest networks, and the cost of one CartPole iteration at the start and the end of a
// run. Networks of the last iterations are built quickly from random frozen blocks; the timed
// code is the real training code.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "bench.hpp"
#include "micarl/feature_store.hpp"
#include "micarl/micarl.hpp"

namespace micarl::bench {

namespace {

// Appends `blocks` frozen blocks with PyTorch's default weights (uniform in ±1/sqrt(fan_in)).
void grow_randomly(CascadeQNetwork& net, int blocks, Rng& rng) {
  for (int k = 0; k < blocks; ++k) {
    const int d = net.block_input_size(net.blocks());  // every feature, or the fan-in's
    const double bound = 1 / std::sqrt(static_cast<double>(d));
    Eigen::MatrixXf w(d, net.block_size());
    Eigen::VectorXf b(net.block_size());
    for (auto& v : w.reshaped()) v = static_cast<float>(rng.uniform(-bound, bound));
    for (auto& v : b) v = static_cast<float>(rng.uniform(-bound, bound));
    net.add_block(w, b);
  }
}

double peak_rss_mb() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024;
  return 0;
}

void sgemm() {
  const int n = 1024;
  const Eigen::MatrixXf a = Eigen::MatrixXf::Random(n, n), b = Eigen::MatrixXf::Random(n, n);
  Eigen::MatrixXf c(n, n);
  c.noalias() = a * b;  // warm-up
  // Best of three rounds of 30 products (~0.5 s each): a sustained rate, comparable with the
  // training figure below, which is also the best of three runs of about that length.
  const int products = 30;
  double best = 1e30;
  for (int rep = 0; rep < 3; ++rep) {
    const auto start = thread_cpu_clock::now();
    for (int p = 0; p < products; ++p) c.noalias() = a * b;
    best = std::min(best, seconds_since(start));
  }
  report("sgemm", 2.0 * n * n * n * products / best * 1e-9, "GFLOP/s");
}

// n = 50 at iteration 100 (the new block reads 4 + 99*50 = 4954 features): collection, then a
// few epochs of fit_delta (best of three). Useful multiply-adds per epoch: forward and weight gradient of
// [block; delta head] over the old features for every minibatch state, the new units' part of
// the head, and (from the second epoch on) the targets' pass over every stored state.
void training_n50() {
  double fp32_rate = 0;
  for (bool bf16 : {false, true}) {
    if (bf16 && !kBf16Kernels) break;
    MicaRLSettings s;
    s.block_size = 50;
    s.epochs = 4;
    s.bf16 = bf16;
    MicaRL agent("CartPole-v1", s, 1);
    Rng rng(2);
    grow_randomly(agent.mutable_network(), 99, rng);
    const CascadeQNetwork& net = agent.network();
    const double d = net.feature_size(), n = s.block_size, a = net.action_count();

    auto start = thread_cpu_clock::now();
    agent.collect_transitions();
    const double collect_seconds = seconds_since(start);
    if (!bf16) {  // acting is float in both precisions
      double cascade = 0;  // multiply-adds of the cascade and the sum head per state
      for (int k = 0; k < net.blocks(); ++k) cascade += double(net.block_input_size(k)) * n;
      cascade += d * a;
      const double collect_rate = 2 * cascade * agent.state_count() / collect_seconds * 1e-9;
      report("micarl_collect_n50_gflops", collect_rate, "GFLOP/s");
      if (fma_peak_fp32() > 0) report("micarl_collect_n50_of_peak", collect_rate / fma_peak_fp32(), "x");
    }

    double fit_seconds = 1e30;  // the best of three (the machine may be shared)
    for (int rep = 0; rep < 3; ++rep) {
      agent.add_block();  // a fresh block and delta head each time
      start = thread_cpu_clock::now();
      agent.fit_delta();
      fit_seconds = std::min(fit_seconds, seconds_since(start));
    }
    const double batches = s.samples / s.batch;
    const double per_state_minibatch = 2 * d * (n + a) + 3 * a * n;  // forward + weight gradient
    const double per_state_targets = d * (n + a) + a * n;
    const double macs = s.epochs * batches * s.batch * per_state_minibatch +
                        (s.epochs - 1) * double(agent.state_count()) * per_state_targets;
    const double rate = 2 * macs / fit_seconds * 1e-9;
    const std::string name = bf16 ? "micarl_train_n50_bf16" : "micarl_train_n50";
    report((name + "_gflops").c_str(), rate, "GFLOP/s");
    if (fma_peak_fp32() > 0) report((name + "_of_peak").c_str(), rate / fma_peak_fp32(), "x");
    if (bf16) report("micarl_train_n50_bf16_over_fp32", rate / fp32_rate, "x");
    report((name + "_epoch").c_str(), fit_seconds / s.epochs, "s");
    if (!bf16) report("micarl_n50_peak_rss", peak_rss_mb(), "MB");
    fp32_rate = rate;
  }
}

// Acting: one round of collection (the K = 16 copies' new states through the cascade of 99 frozen
// blocks of n = 50, one pass over each block's weights for all of them), and a single state (the
// authors' one environment, --envs 1).
void acting_n50() {
  CascadeQNetwork net(4, 2, 50, Activation::tanh);
  Rng rng(4);
  grow_randomly(net, 99, rng);
  double macs = 0;  // per state
  for (int k = 0; k < net.blocks(); ++k) macs += double(net.block_input_size(k)) * net.block_size();
  for (int states : {16, 1}) {
    Eigen::MatrixXf phi(net.feature_size(), states);
    phi.topRows(4).setRandom();
    const int rounds = states == 16 ? 40 : 200;
    double best = 1e30;
    for (int rep = 0; rep < 3; ++rep) {
      const auto start = thread_cpu_clock::now();
      for (int r = 0; r < rounds; ++r) net.complete_features(phi);
      best = std::min(best, seconds_since(start));
    }
    const double rate = 2 * macs * states * rounds / best * 1e-9;
    const std::string name = "micarl_act_n50_envs" + std::to_string(states);
    report(name.c_str(), rate, "GFLOP/s");
    if (fma_peak_fp32() > 0) report((name + "_of_peak").c_str(), rate / fma_peak_fp32(), "x");
  }
}

// Seconds of one iterate() (collection, block, 64 epochs, merge) for CartPole, n = 10.
void cartpole_iterations() {
  MicaRLSettings s;
  {
    MicaRL agent("CartPole-v1", s, 1);
    const auto start = thread_cpu_clock::now();
    agent.iterate();
    report("micarl_cartpole_n10_iteration_1", seconds_since(start), "s");
  }
  {
    MicaRL agent("CartPole-v1", s, 1);
    Rng rng(3);
    grow_randomly(agent.mutable_network(), 99, rng);
    const auto start = thread_cpu_clock::now();
    agent.iterate();
    report("micarl_cartpole_n10_iteration_100", seconds_since(start), "s");
  }
}

// Seconds of one iterate() (collection, block, 64 epochs, merge; no evaluation) for Acrobot, n = 50,
// at iterations 50, 100, 200 and 300 (a network of i - 2 random frozen blocks, then one iteration
// untimed, so that the timed one finds the feature store's pages already touched up to the
// previous iteration's width, as in a run: a fresh agent at i = 300 would first zero 600 MB of
// pages that a run touched long before), for the paper's
// cascade and for --fan-in 50; and each one's log-log slope over the four (least squares): about 2
// when acting's quadratic cost dominates, at most 1 when the cost per iteration grows linearly;
// and from each fit a whole run (1M steps full, 3M steps with the fan-in) and their ratio.

// GB/s of one core reading a 600 MB array (the feature store's size at i = 300, n = 50) from
// memory, the best of three sums (Eigen's packets, so the adds never wait on each other).
double memory_read_bandwidth() {
  Eigen::VectorXf a = Eigen::VectorXf::Ones(150'000'000);
  double best = 0, sink = 0;
  for (int rep = 0; rep < 3; ++rep) {
    const auto start = thread_cpu_clock::now();
    sink += a.sum();
    best = std::max(best, a.size() * sizeof(float) / seconds_since(start) * 1e-9);
  }
  if (sink != 3.0 * a.size()) std::printf("bench: (memory_read_bandwidth's sum is off: %g)\n", sink);
  return best;
}
}  // namespace

void cost() {
  const int iterations[] = {50, 100, 200, 300};
  // The variants timed: the paper's cascade (1M steps), --fan-in 50 (3M steps), and --fan-in 50
  // with --precision bf16 where this binary has the bf16 kernels (the delta head's passes over
  // the store read its bf16 copy: half the bytes).
  struct Variant { std::string name; int fan_in; bool bf16; int run_iterations; };
  std::vector<Variant> variants = {{"full", CascadeQNetwork::kAllUnits, false, 100}, {"fan_in_50", 50, false, 300}};
  if (kBf16Kernels) variants.push_back({"fan_in_50_bf16", 50, true, 300});
  double full_run = 0;  // seconds of the full cascade's 1M-step run, from its fit
  for (const Variant& v : variants) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int i : iterations) {
      MicaRLSettings s;
      s.block_size = 50;
      s.eta = 1;
      s.iterations = 300;
      s.fan_in = v.fan_in;
      s.bf16 = v.bf16;
      MicaRL agent("Acrobot-v1", s, 1);
      Rng rng(5);
      grow_randomly(agent.mutable_network(), i - 2, rng);
      agent.iterate();  // iteration i - 1, untimed: the store's pages touched, as a run leaves them
      const auto start = thread_cpu_clock::now();
      agent.iterate();  // iteration i
      const double seconds = seconds_since(start);
      report(("micarl_acrobot_n50_" + v.name + "_iteration_" + std::to_string(i)).c_str(), seconds, "s");
      const double x = std::log(double(i)), y = std::log(seconds);
      sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    const double k = std::size(iterations);
    const double slope = (k * sxy - sx * sy) / (k * sxx - sx * sx), intercept = (sy - slope * sx) / k;
    report(("micarl_acrobot_n50_" + v.name + "_slope").c_str(), slope, "x");
    // A whole run from the fit seconds(i) = exp(intercept) i^slope: the paper's 100 iterations (1M
    // steps) for the full cascade, 300 (3M steps) for the fan-in; the same machine, the same run.
    double run = 0;
    for (int i = 1; i <= v.run_iterations; ++i) run += std::exp(intercept) * std::pow(double(i), slope);
    report(("micarl_acrobot_n50_" + v.name + "_run_" + std::to_string(v.run_iterations) + "_fit").c_str(), run / 60, "min");
    if (v.fan_in == CascadeQNetwork::kAllUnits)
      full_run = run;
    else
      report(("micarl_acrobot_n50_" + v.name + "_3M_over_full_1M").c_str(), run / full_run, "x");
  }
  // The fan-in run's floor: every epoch of iteration i reads the feature store, phi_{i-1} of at
  // least `samples` states (feature_store.hpp), from memory twice (the targets' pass and the
  // minibatches; a minibatch's second read, its gradient, finds it in cache), so 2 E sum_i bytes(i)
  // at the measured bandwidth, whatever the arithmetic: against the full cascade's 1M-step run.
  // With bf16 the two passes read the store's bf16 copy (2 bytes a value, rows padded to 32).
  const double bandwidth = memory_read_bandwidth();
  report("memory_read_bandwidth", bandwidth, "GB/s");
  MicaRLSettings s;
  s.block_size = 50;
  const int inputs = MicaRL("Acrobot-v1", s, 1).network().feature_size();
  for (const Variant& v : variants) {
    if (v.fan_in == CascadeQNetwork::kAllUnits) continue;
    double bytes = 0;
    for (int i = 1; i <= v.run_iterations; ++i) {
      const double rows = FeatureStore::padded(inputs + (i - 1) * s.block_size);
      bytes += 2.0 * s.epochs * s.samples * (v.bf16 ? 2 * std::ceil(rows / 32) * 32 : sizeof(float) * rows);
    }
    const double floor_seconds = bytes / (bandwidth * 1e9);
    report(("micarl_acrobot_n50_" + v.name + "_run_300_store_reads").c_str(), floor_seconds / 60, "min");
    report(("micarl_acrobot_n50_" + v.name + "_store_reads_over_full_1M").c_str(), floor_seconds / full_run, "x");
  }
}

void micarl() {
  sgemm();
  acting_n50();
  training_n50();
  cartpole_iterations();
}

}  // namespace micarl::bench
