// `micarl train --algo micarl`: MicaRL's options (their defaults are MicaRLSettings'), their
// checks, its cost model and its run: the agent of micarl.hpp, one results row per iteration,
// through the run loop every algorithm shares (io/run_loop.hpp).
#include <algorithm>
#include <cstdio>
#include <string>

#include "common/algorithms.hpp"
#include "evaluation.hpp"
#include "io/run_loop.hpp"
#include "micarl/micarl.hpp"
#include "micarl/micarl_limits.hpp"

namespace micarl {

namespace {

void add_micarl_options(po::options_description& o) {
  const MicaRLSettings d;
  o.add_options()
      ("n", po::value<int>()->default_value(d.block_size), "hidden units added per iteration")
      ("eta", po::value<double>()->default_value(d.eta, "0.1"), "inverse temperature: pi ∝ exp(eta * sum of past Q)")
      ("epochs", po::value<int>()->default_value(d.epochs), "E, fitted-Q epochs per iteration (the paper's 64; the authors' code ran 65)")
      ("iterations", po::value<int>()->default_value(d.iterations), "NB_ITER, policy iterations")
      ("samples", po::value<int>()->default_value(d.samples), "NB_SAMP, transitions collected per iteration")
      ("batch", po::value<int>()->default_value(d.batch), "minibatch size")
      ("lr", po::value<double>()->default_value(d.lr, "0.001"), "Adam learning rate")
      ("gamma", po::value<double>()->default_value(d.gamma, "0.99"), "discount")
      ("activation", po::value<std::string>()->default_value("tanh"), "activation of the hidden units: tanh|relu")
      ("envs", po::value<int>()->default_value(d.envs),
       "K environment copies stepped together during collection, so that choosing their actions is one "
       "batched product (1: one environment, the authors' sampling; with 16 each copy still makes 625 "
       "steps per iteration, more than an episode's 500)")
      ("precision", po::value<std::string>()->default_value("fp32"),
       "fp32|bf16: the inputs of training's products (feature store, block and delta weights) as float, or "
       "rounded to bfloat16 with float sums (master weights, heads, Adam and acting stay float; needs a CPU "
       "with AVX512_BF16). With --fan-in, bf16 is the delta head's products over every feature; the "
       "block's over its own inputs stay float")
      ("scale-states", po::value<std::string>()->default_value("all"),
       "all|s: the states whose pre-activations scale and centre a new unit: every state stored in the "
       "iteration (s, the last s' of each copy, reset states), or the transitions' states s only (the "
       "authors' code)")
      // No default_value: a run records fan-in in its settings only when it is given, so that every
      // run of the paper's cascade keeps the settings record (and checkpoint) it had before the option.
      ("fan-in", po::value<std::string>(),
       "all|M (default all, the paper's cascade): a new block reads the inputs and the M most recent hidden "
       "units only (the heads still read every feature), so that an iteration's cost grows linearly");
}

// --fan-in: "all" or a whole number of units (0: the inputs only).
int parse_fan_in(const po::variables_map& vm) {
  if (!vm.count("fan-in")) return CascadeQNetwork::kAllUnits;
  const std::string text = vm["fan-in"].as<std::string>();
  if (text == "all") return CascadeQNetwork::kAllUnits;
  std::size_t used = 0;
  long value = -1;
  try {
    value = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || value < 0 || value > 100000000)
    throw ConfigError("--fan-in must be all or a whole number of hidden units from 0 (got '" + text + "')");
  return static_cast<int>(value);
}

// Reads and checks the options (ConfigError on a bad value, before any work).
MicaRLSettings micarl_settings(const po::variables_map& vm) {
  for (const char* name : {"n", "epochs", "iterations", "samples", "batch", "envs"}) require_positive<int>(vm, name);
  for (const char* name : {"eta", "lr"}) require_positive<double>(vm, name);
  MicaRLSettings s;
  s.block_size = vm["n"].as<int>();
  s.eta = vm["eta"].as<double>();
  s.epochs = vm["epochs"].as<int>();
  s.iterations = vm["iterations"].as<int>();
  s.samples = vm["samples"].as<int>();
  s.batch = vm["batch"].as<int>();
  s.lr = vm["lr"].as<double>();
  s.gamma = vm["gamma"].as<double>();
  s.envs = vm["envs"].as<int>();
  if (!(s.gamma >= 0 && s.gamma <= 1)) throw ConfigError("--gamma must be in [0, 1] (got " + std::to_string(s.gamma) + ")");
  if (s.batch > s.samples) throw ConfigError("--batch must not exceed --samples");
  if (s.envs > s.samples) throw ConfigError("--envs must not exceed --samples");
  const std::string precision = vm["precision"].as<std::string>();
  if (precision != "fp32" && precision != "bf16")
    throw ConfigError("--precision must be fp32 or bf16 (got '" + precision + "')");
  s.bf16 = precision == "bf16";
  if (s.bf16 && !kBf16Kernels)
    throw ConfigError("--precision bf16 needs the bf16 kernels: this binary was built for a CPU without "
                      "AVX512_BF16 (use fp32, or build with -march for a CPU that has it)");
  const std::string scale_states = vm["scale-states"].as<std::string>();
  if (scale_states != "all" && scale_states != "s")
    throw ConfigError("--scale-states must be all or s (got '" + scale_states + "')");
  s.scale_over_s = scale_states == "s";
  s.fan_in = parse_fan_in(vm);
  try {
    s.activation = parse_activation(vm["activation"].as<std::string>());
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("--activation: ") + e.what());
  }
  return s;
}

void run_micarl(const po::variables_map& vm, const RunSpec& spec) {
  const MicaRLSettings s = micarl_settings(vm);
  check_micarl_limits(s, spec.env_id, std::max(spec.eval_episodes, spec.eval_end_episodes));  // before any work
  MicaRL agent(spec.env_id, s, spec.seed);  // an unknown environment fails here, before any file
  Rng eval_rng = agent.split_rng();          // evaluation's own stream: training does not depend on it
  // Iteration i trains a block reading obs + (i-1) n features: its cost grows about linearly
  // (with a fan-in, the block's part stays flat and the delta head's, over every feature, grows).
  const double obs = agent.network().input_size(), n = s.block_size, actions = agent.network().action_count();
  const double fan_in = s.fan_in;
  const auto weight = [=](long i) {
    const double features = obs + n * static_cast<double>(i);
    return fan_in < 0 ? features : obs + std::min(fan_in, n * static_cast<double>(i)) + features * actions / n;
  };
  // The progress lines name the setting: two grid runs side by side differ only in n, eta or E.
  char setting[96];
  std::snprintf(setting, sizeof setting, " n%d eta%g E%d seed ", s.block_size, s.eta, s.epochs);
  RunLog log(spec.out, "micarl " + spec.env_id + setting + std::to_string(spec.seed), s.iterations, spec.quiet,
             weight);
  RunRows rows;
  rows.total_rows = s.iterations;  // one row per iteration of Alg. 1
  rows.train_row = [&](long i) {
    const IterationResult r = agent.iterate();
    RunRow row;
    row.iteration = i;
    row.steps = r.steps;
    row.reward = r.reward;
    // pi_{i+1} on fresh episodes of a separate environment, sampling from the policy.
    row.eval_reward = evaluate_policy(spec.env_id, spec.eval_episodes, eval_rng,
                                      [&](const Eigen::Ref<const Eigen::MatrixXf>& obs, int* actions) {
                                        agent.act(obs, actions, eval_rng);
                                      });
    // The same policy on the row's paired episodes, the protocol every algorithm shares.
    row.eval_end = evaluate_at_row_end(spec.env_id, spec.eval_end_episodes, spec.seed, i,
                                       [&](const Eigen::Ref<const Eigen::MatrixXf>& obs, int* actions, Rng& rng) {
                                         agent.act(obs, actions, rng);
                                       });
    row.loss = r.loss;
    row.entropy = r.entropy;
    row.kl = r.kl;
    row.hidden = r.hidden;
    return row;
  };
  rows.save = [&](CheckpointWriter& state) {
    agent.save(state);
    state.put_rng(eval_rng);
  };
  rows.load = [&](CheckpointReader& saved) {
    agent.load(saved);
    saved.get_rng(eval_rng);
  };
  rows.progress = [&](CheckpointReader&, long) { return RunProgress{agent.iteration(), agent.steps()}; };
  run_rows(log, spec, rows);
}

Algorithm micarl_algorithm() {
  return {"micarl", "the paper's algorithm (Alg. 1): cascade network, Boltzmann policy over the sum of past Q",
          add_micarl_options, run_micarl, [](const po::variables_map& vm, const RunSpec& spec) {
            const MicaRLSettings s = micarl_settings(vm);
            check_micarl_limits(s, spec.env_id, std::max(spec.eval_episodes, spec.eval_end_episodes));  // as a run
            const auto env = make_environment(spec.env_id);
            return micarl_run_seconds(s, env->observation_size(), env->action_count());
          }};
}

// `--algo micarl`, first in the list: the paper's algorithm.
const AlgorithmRegistrar registrar(0, micarl_algorithm);

}  // namespace

}  // namespace micarl
