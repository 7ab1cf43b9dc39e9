// `train --estimate-seconds`: a run's wall time on one core of the AVX-512 machine that made most
// stored runs, which `make slurm` turns into a time limit, against the timings of runs alone
// there that the model was calibrated on (an earlier session's readings: no log of them is
// stored; the stored runs' provenance has their wall times under load).
#include <doctest/doctest.h>

#include <filesystem>
#include <string>

#include "cli_helpers.hpp"
#include "io/provenance.hpp"
#include "micarl/micarl_limits.hpp"
#include "results/registry.hpp"
#include "results/results_table.hpp"

using namespace micarl::testing;

namespace {

const std::string kOut = "build/test_run_cost.out";
const std::string kErr = "build/test_run_cost.err";

// The estimate for `train ARGS` (-1 if the command failed).
double estimate(const std::string& args) {
  if (run_trainer(args + " --estimate-seconds", kOut, kErr) != 0) return -1;
  return std::stod(read_text(kOut));
}

}  // namespace

TEST_CASE("the estimates match the timings the cost model was calibrated on") {
  // Alone on the machine: CartPole n = 10 31 s, Acrobot n = 50 547 s, Acrobot n = 50 with one
  // environment copy 909 s; the stored DQN runs 89 to 168 s, A2C 2 to 3 s.
  CHECK(estimate("--config configs/micarl-CartPole-v1-n10-eta0.1.ini") == doctest::Approx(31).epsilon(0.1));
  CHECK(estimate("--config configs/micarl-Acrobot-v1-n50-eta1.ini") == doctest::Approx(547).epsilon(0.1));
  CHECK(estimate("--config configs/micarl-Acrobot-v1-n50-eta1.ini --envs 1") == doctest::Approx(909).epsilon(0.25));
  const double dqn = estimate("--config configs/dqn-CartPole-v1.ini");
  CHECK(dqn >= 168);
  CHECK(dqn < 2 * 168);
  CHECK(estimate("--config configs/a2c-Pendulum-v1.ini") <= 10);
  // Twice the epochs, about twice the training; ten times the steps, ten times the time.
  const double e128 = estimate("--config configs/sweep.ini --env Acrobot-v1 --n 50 --eta 1 --epochs 128");
  CHECK(e128 > 1.5 * 547);
  CHECK(estimate("--config configs/dqn-CartPole-v1.ini --steps 10000000") == doctest::Approx(10 * dqn).epsilon(0.01));
}

TEST_CASE("--estimate-seconds trains nothing and writes nothing, but refuses bad settings") {
  const std::string out = "build/test_run_cost_never.csv";
  std::filesystem::remove(out);
  CHECK(estimate("--config configs/micarl-CartPole-v1-n10-eta0.1.ini --out " + out) > 0);
  CHECK(!std::filesystem::exists(out));
  CHECK(!std::filesystem::exists(out + ".checkpoint"));
  CHECK(run_trainer("--algo micarl --env CartPole-v1 --n 0 --estimate-seconds", kOut, kErr) == 2);
  CHECK(read_text(kErr).find("--n must be positive") != std::string::npos);
  CHECK(run_trainer("--algo dqn --env Nowhere-v0 --estimate-seconds", kOut, kErr) == 2);
}

TEST_CASE("the MicaRL estimate grows with the network and with fewer environment copies") {
  micarl::MicaRLSettings s;
  const double base = micarl::micarl_run_seconds(s, 4);
  s.block_size *= 2;
  CHECK(micarl::micarl_run_seconds(s, 4) > 3 * base);  // about n^2 in both products
  s.envs = 1;
  const double one_copy = micarl::micarl_run_seconds(s, 4);
  s.envs = 16;
  CHECK(one_copy > micarl::micarl_run_seconds(s, 4));
}

TEST_CASE("with --fan-in, the estimates match the stored fan-in runs the model's memory term was fit to") {
  // Every fan-in configuration of the registry (its comparisons and its longer runs) that has stored
  // runs. The model's memory term was fit to runs made on a Zen 3 core: a native build there records
  // march = znver3 with -march=native. Against the fastest of those seeds the estimate is within
  // 0.6 to 1.6 times its wall time. They were made two at a time, sharing the memory bandwidth that a
  // fan-in iteration is bound by; one beside lighter work runs faster (MountainCar fan50 seed 1,
  // beside a run of the authors' code: 284 s against 409 estimated). Counting multiply-adds alone,
  // the model gave a sixth to a twelfth of the wall time. A run built for a named -march (ARCH=) ran
  // on another machine: its memory-bound iterations ran up to three times faster there (MountainCar
  // n = 10 over 300 iterations on the Zen 5, beside the authors' code: 250 s against 732), so
  // against those only the order of magnitude is checked (a quarter to four times).
  const auto registry = micarl::read_registry("configs/experiments.mk");
  std::vector<std::string> pairs = registry.words("fan_in_ablations");
  for (const auto& env : registry.words("envs"))
    for (const auto& pair : registry.words("long_runs." + env)) pairs.push_back(pair);
  int compared = 0, elsewhere = 0;
  for (std::string config : pairs) {
    config[config.find(':')] = '-';
    const std::string dir = "results/runs/" + config;
    if (!std::filesystem::is_directory(dir)) continue;
    double fastest = 0, fastest_elsewhere = 0;  // on the fit's machine; on another
    for (const auto& [seed, csv] : micarl::seed_files_in(dir)) {
      const auto provenance = micarl::read_provenance(dir + "/seed" + std::to_string(seed) + ".provenance");
      const double wall = std::stod(provenance.at("wall_seconds"));
      const bool fit_machine = provenance.at("march") == "znver3" && provenance.at("cxxflags").find("-march=native") != std::string::npos;
      double& best = fit_machine ? fastest : fastest_elsewhere;
      if (best == 0 || wall < best) best = wall;
    }
    const double e = fastest || fastest_elsewhere ? estimate("--config configs/" + config + ".ini") : 0;
    if (fastest > 0) {
      INFO(config << ": estimate " << e << " s, fastest stored seed of the fit's machine " << fastest << " s");
      CHECK(e > 0.6 * fastest);
      CHECK(e < 1.6 * fastest);
      ++compared;
    }
    if (fastest_elsewhere > 0) {
      INFO(config << ": estimate " << e << " s, fastest stored seed of another machine " << fastest_elsewhere << " s");
      CHECK(e > 0.25 * fastest_elsewhere);
      CHECK(e < 4 * fastest_elsewhere);
      ++elsewhere;
    }
  }
  CHECK(compared >= 7);  // the CartPole, Acrobot and Pendulum comparisons and CartPole's longer run
  CHECK(elsewhere >= 3);  // MountainCar's two comparisons and its n = 10 longer run, made on the Zen 5
}
