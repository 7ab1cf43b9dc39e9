// The claim verdicts, on a hand-made results tree whose answers are known.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <tuple>

#include "results/claims.hpp"
#include "results/registry.hpp"
#include "results/results_table.hpp"
#include "io/run_log.hpp"
#include "results/seed_statistics.hpp"

using namespace micarl;
namespace fs = std::filesystem;

namespace {

// Five seeds of CONFIG whose reward (or eval_reward) follows reward(row, seed).
template <class Reward>
void write_runs(const std::string& root, const std::string& config, Reward&& reward, double loss = 1e-3,
                double entropy = 0.65, double kl = 1e-4, int seeds = 5, int rows = 100) {
  fs::create_directories(root + "/runs/" + config);
  for (int seed = 1; seed <= seeds; ++seed) {
    std::ofstream f(root + "/runs/" + config + "/seed" + std::to_string(seed) + ".csv");
    f << RunLog::header(RunSchema::micarl, false) << "\n";
    for (int row = 1; row <= rows; ++row) {
      const double r = reward(row, seed);
      f << row << "," << row * 10000 << "," << r << "," << r << "," << loss << "," << entropy << ","
        << (row == 1 ? 0.1 : kl) << ",10,1.0\n";
    }
  }
}

const ClaimCheck& find(const std::vector<ClaimCheck>& checks, const std::string& what) {
  for (const auto& c : checks)
    if (c.what.find(what) != std::string::npos) return c;
  FAIL("no check " << what);
  return checks.front();
}

// The package's own registry (configs/experiments.mk): its environments, best settings, seeds and grid.
ClaimInputs inputs(const std::string& root) {
  ClaimInputs in;
  in.results_dir = root;
  apply_registry(in, read_registry("configs/experiments.mk"));
  in.ablations.clear();  // (each test names its own)
  return in;
}

}  // namespace

TEST_CASE("C6 over environments with different numbers of seeds stored: the verdict says 5-10 seeds, not the last one's") {
  const std::string root = "build/test_claims_c6_seeds";
  fs::remove_all(root);
  // About as good as DQN: CartPole (seeds 1-10) and Acrobot exactly; Pendulum and MountainCar
  // spread widely around 16% worse, so that each is inconclusive and C6 (3 of 4 needed) is too.
  write_runs(root, "micarl-CartPole-v1-n10-eta0.1", [](int, int) { return 480.0; }, 1e-3, 0.65, 1e-4, 10);
  write_runs(root, "dqn-CartPole-v1", [](int, int) { return 480.0; }, 1e-3, 0.65, 1e-4, 10);
  write_runs(root, "micarl-Acrobot-v1-n50-eta1", [](int, int) { return -80.0; });
  write_runs(root, "dqn-Acrobot-v1", [](int, int) { return -80.0; });
  const auto wide = [](int, int seed) { return seed % 2 ? -140.0 : -80.0; };
  write_runs(root, "micarl-Pendulum-v1-n50-eta0.1", wide);
  write_runs(root, "dqn-Pendulum-v1", [](int, int) { return -100.0; });
  write_runs(root, "micarl-MountainCar-v0-n50-eta0.1", wide);
  write_runs(root, "dqn-MountainCar-v0", [](int, int) { return -100.0; });
  const auto checks = evaluate_claims(inputs(root));
  const ClaimCheck& c6 = find(checks, "MicaRL is superior or comparable to DQN on three of the four environments (the paper's curves");
  CHECK(c6.verdict == "inconclusive at 5 seeds (2 hold, 2 inconclusive)");
  CHECK(c6.verdict10 == "inconclusive at 5-10 seeds (2 hold, 2 inconclusive)");
  fs::remove_all(root);
}

TEST_CASE("claim C1 holds for a curve that reaches 500 and stays, fails for one that drops, and missing runs are 'not run'") {
  const std::string root = "build/test_claims_a";
  fs::remove_all(root);
  write_runs(root, "micarl-CartPole-v1-n10-eta0.1", [](int row, int) { return row < 15 ? 30.0 * row : 500.0; });
  // DQN: every seed reaches 500 and later collapses; A2C is missing.
  write_runs(root, "dqn-CartPole-v1", [](int row, int seed) { return (row + seed) % 20 < 10 ? 500.0 : 150.0; });
  auto checks = evaluate_claims(inputs(root));
  CHECK(find(checks, "reaches 500 after a brief phase").verdict == "holds");
  CHECK(find(checks, "Bellman residual falls").verdict == "holds");
  CHECK(find(checks, "KL between successive").verdict == "holds");
  CHECK(find(checks, "entropy stays high").verdict == "holds");
  CHECK(find(checks, "the phase before MicaRL reaches 500 is brief (its training").verdict == "holds");  // 150 000 steps
  CHECK(find(checks, "the phase before MicaRL reaches 500 is brief (its training").measured.find("steps to 475 1.5e+05") == 0);
  // 5 of 5 seeds fall back: the exact interval [0.478, 1] still holds one half; 6 of 6 would not.
  CHECK(find(checks, "DQN reaches 500 at times").verdict ==
        "inconclusive at 5 seeds (6 seeds would decide it, if the share stays 1)");
  CHECK(find(checks, "A2C reaches 500 at times").verdict == "not run");
  CHECK(find(checks, "A2C reaches 500 at times").measured.find("a2c-CartPole-v1/seed{1,2,3,4,5}.csv") != std::string::npos);
  CHECK(find(checks, "more sensitive to eta").verdict == "not run");

  fs::remove_all(root);
  write_runs(root, "micarl-CartPole-v1-n10-eta0.1", [](int row, int) { return row < 50 ? 500.0 : 300.0; }, 0.5, 0.2);
  checks = evaluate_claims(inputs(root));
  CHECK(find(checks, "reaches 500 after a brief phase").verdict == "does not hold");
  CHECK(find(checks, "the phase before MicaRL reaches 500 is brief").verdict == "holds");  // at once
  CHECK(find(checks, "Bellman residual falls").verdict == "does not hold");
  CHECK(find(checks, "entropy stays high").verdict == "does not hold");
  fs::remove_all(root);
}

TEST_CASE("claim C3 counts seeds: a share with its exact interval holds, does not hold or is inconclusive, at 5 and 10 seeds") {
  const std::string root = "build/test_claims_b";
  fs::remove_all(root);
  // Ten seeds each: MicaRL flat at -200 with a uniform policy, DQN learning on every seed, A2C
  // learning on every seed too (so "A2C learns nothing" fails), MicaRL --envs 1 learning on
  // seeds 1-5 only (half of ten).
  write_runs(root, "micarl-MountainCar-v0-n50-eta0.1", [](int, int) { return -200.0; }, 1e-4, 0.99, 1e-4, 10);
  write_runs(root, "dqn-MountainCar-v0", [](int row, int) { return row < 30 ? -200.0 : -130.0; }, 1e-3, 0.65, 1e-4, 10);
  write_runs(root, "a2c-MountainCar-v0", [](int, int) { return -150.0; }, 1e-3, 0.65, 1e-4, 10);
  write_runs(root, "micarl-MountainCar-v0-n50-eta0.1-envs1", [](int row, int seed) { return seed <= 5 && row > 50 ? -120.0 : -200.0; },
             1e-4, 0.99, 1e-4, 10);
  const auto checks = evaluate_claims(inputs(root));
  const ClaimCheck& nothing = find(checks, "MountainCar: MicaRL learns nothing");
  // 5 of 5: [0.478, 1] straddles 1/2; 10 of 10: [0.692, 1] clears it.
  CHECK(nothing.verdict == "inconclusive at 5 seeds (6 seeds would decide it, if the share stays 1)");
  CHECK(nothing.measured == "share of seeds 1, 95% exact (Clopper-Pearson) interval [0.4782, 1]; 5 of 5 seeds");
  CHECK(nothing.verdict10 == "holds");
  CHECK(nothing.measured10 == "share of seeds 1, 95% exact (Clopper-Pearson) interval [0.6915, 1]; 10 of 10 seeds");
  CHECK(find(checks, "MountainCar: DQN does learn").verdict10 == "holds");
  CHECK(find(checks, "MountainCar: MicaRL's policies at all iterations").verdict10 == "holds");
  // 0 of 10 learn nothing: [0, 0.308] is below 1/2.
  CHECK(find(checks, "MountainCar: A2C learns nothing").verdict.rfind("inconclusive at 5 seeds (6 seeds", 0) == 0);
  CHECK(find(checks, "MountainCar: A2C learns nothing").verdict10 == "does not hold");
  // --envs 1: all of seeds 1-5 learn (0 of 5 learn nothing), half of ten: on the edge, which no
  // number of seeds decides.
  const ClaimCheck& half = find(checks, "MountainCar: MicaRL learns nothing (--envs 1");
  CHECK(half.verdict == "inconclusive at 5 seeds (6 seeds would decide it, if the share stays 0)");
  CHECK(half.verdict10 == "inconclusive at 10 seeds (the estimate sits on the criterion's edge: no number of seeds decides it)");
  const std::string md = claims_markdown(checks);
  CHECK(md.find("| C3 | MountainCar: DQN does learn |") != std::string::npos);
  CHECK(md.find("At seeds 1-10 (the ") != std::string::npos);
  fs::remove_all(root);
}

TEST_CASE("how many seeds would decide an inconclusive share: the binomial count for the share seen") {
  const std::string root = "build/test_claims_b2";
  fs::remove_all(root);
  // 4 of 5 seeds learn nothing (0.8, exact interval [0.284, 0.995]). The verdict names the
  // smallest number of seeds at which a share of 0.8 (rounded) has an exact interval above 1/2.
  write_runs(root, "micarl-MountainCar-v0-n50-eta0.1", [](int row, int seed) { return seed == 5 && row > 50 ? -150.0 : -200.0; },
             1e-4, 0.99);
  const auto checks = evaluate_claims(inputs(root));
  const ClaimCheck& c = find(checks, "MountainCar: MicaRL learns nothing");
  int expected = 0;
  for (int n = 6; n <= 1000 && !expected; ++n)
    if (clopper_pearson(static_cast<int>(std::lround(0.8 * n)), n).low > 0.5) expected = n;
  CHECK(expected > 6);
  CHECK(c.verdict == "inconclusive at 5 seeds (" + std::to_string(expected) + " seeds would decide it, if the share stays 0.8)");
  CHECK(c.verdict10 == "not run (seeds 6-10 not stored)");
  fs::remove_all(root);
}

TEST_CASE("claim C5 over a complete grid: eta against n per environment, and E = 128 against E = 64") {
  const std::string root = "build/test_claims_grid";
  // Seed 1 of each of the 120 settings, a flat curve at final(env, n, eta, E).
  const ClaimInputs grid = inputs(root);
  auto write_grid = [&](auto&& final_reward) {
    fs::remove_all(root);
    for (const std::string& env : grid.envs)
      for (int n : grid.sweep_n)
        for (std::size_t i = 0; i < grid.sweep_eta.size(); ++i)
          for (int e : grid.sweep_epochs) {
            const double r = final_reward(env, n, static_cast<int>(i), e);
            write_runs(root, sweep_config(env, n, grid.sweep_eta[i], e), [r](int, int) { return r; }, 1e-3, 0.65, 1e-4, 1);
          }
  };
  // eta moves the reward by 100 per step of the grid, n by at most 40, and E by 2%; except on
  // MountainCar, where only n moves it.
  write_grid([](const std::string& env, int n, int eta, int e) {
    const double r = env == "MountainCar-v0" ? -200.0 + n : 100.0 + 100.0 * eta + n;
    return e == 128 ? 1.02 * r : r;
  });
  auto checks = evaluate_claims(inputs(root));
  const ClaimCheck& eta_vs_n = find(checks, "more sensitive to eta than to n");
  CHECK(eta_vs_n.verdict == "holds (estimate only: one seed per setting)");
  // Range across eta: 400 at each n; range across n: 50 - 10 = 40 at each eta.
  CHECK(eta_vs_n.measured.find("CartPole-v1: eta 400 vs n 40; ") != std::string::npos);
  CHECK(eta_vs_n.measured.find("MountainCar-v0: eta 0 vs n 40; ") != std::string::npos);
  CHECK(eta_vs_n.measured.find("3 of 4 environments") != std::string::npos);
  const ClaimCheck& epochs = find(checks, "E = 64 and E = 128 give similar results");
  CHECK(epochs.verdict == "holds");
  CHECK(epochs.measured.rfind("median relative difference 0.02, 95% expanded percentile bootstrap interval", 0) == 0);
  // Every setting moves by 2%: none of the 60 differs by more than 10%.
  CHECK(epochs.measured.find("the interval resamples the 60 settings; 0 of the 60 settings differ by more than 10% "
                             "(CartPole-v1 0, Acrobot-v1 0, Pendulum-v1 0, MountainCar-v0 0)") != std::string::npos);

  // n moves the reward more than eta everywhere, and E = 128 doubles it.
  write_grid([](const std::string&, int n, int eta, int e) { return (10.0 * n + eta) * (e == 128 ? 2 : 1); });
  checks = evaluate_claims(inputs(root));
  CHECK(find(checks, "more sensitive to eta than to n").verdict == "does not hold (estimate only: one seed per setting)");
  CHECK(find(checks, "more sensitive to eta than to n").measured.find("0 of 4 environments") != std::string::npos);
  CHECK(find(checks, "E = 64 and E = 128 give similar results").verdict == "does not hold");
  // Doubled: all 60 differ by 100%, 15 per environment.
  CHECK(find(checks, "E = 64 and E = 128 give similar results").measured.find("60 of the 60 settings differ by more than 10% "
        "(CartPole-v1 15, Acrobot-v1 15, Pendulum-v1 15, MountainCar-v0 15)") != std::string::npos);

  // The grid's seed is the registry's sweep_seed: the same grid stored as seed 2 is read with
  // sweep_seed = 2, and is missing for sweep_seed = 1.
  for (const auto& entry : fs::recursive_directory_iterator(root + "/runs/sweep"))
    if (entry.path().filename() == "seed1.csv") fs::rename(entry.path(), entry.path().parent_path() / "seed2.csv");
  ClaimInputs second = inputs(root);
  REQUIRE(second.sweep_seed == 1);  // the registry's
  CHECK(find(evaluate_claims(second), "E = 64 and E = 128 give similar results").verdict == "not run");
  second.sweep_seed = 2;
  CHECK(find(evaluate_claims(second), "E = 64 and E = 128 give similar results").verdict == "does not hold");
  fs::remove_all(root);
}

TEST_CASE("a check on some of the seeds only is marked provisional, with how many it rests on") {
  const std::string root = "build/test_claims_c";
  fs::remove_all(root);
  write_runs(root, "dqn-CartPole-v1", [](int, int) { return 300.0; }, 1e-4, 0.99, 1e-4, 2);
  const auto checks = evaluate_claims(inputs(root));
  const ClaimCheck& c = find(checks, "CartPole: DQN does not keep 500 on average");
  CHECK(c.verdict == "holds (provisional: 2 of 5 seeds)");
  CHECK(c.measured.find("seed{3,4,5}.csv") != std::string::npos);
  // Only the checks that read DQN's CartPole runs alone are made on two seeds: the share that
  // falls back and the mean (the eval_end share is not run: no such column).
  CHECK(claims_markdown(checks).find("2 of these verdicts are provisional") != std::string::npos);
  fs::remove_all(root);
}

TEST_CASE("a mean whose t interval straddles its criterion is inconclusive, and the t count says how many seeds would decide it") {
  const std::string root = "build/test_claims_d";
  fs::remove_all(root);
  // DQN's final evaluation rewards 460, 465, 470, 475, 480: mean 470, s = 7.906, half-width
  // 2.776 * 7.906 / sqrt(5) = 9.82 > 5 = the distance to 475. With that spread, t_{n-1} s / sqrt(n)
  // first drops below 5 at n = 13 (4.78; n = 12: 5.02).
  write_runs(root, "dqn-CartPole-v1", [](int, int seed) { return 455.0 + 5 * seed; });
  auto checks = evaluate_claims(inputs(root));
  const ClaimCheck& c = find(checks, "CartPole: DQN does not keep 500 on average");
  CHECK(c.verdict == "inconclusive at 5 seeds (13 seeds would decide it, if the estimate and the spread stay)");
  CHECK(c.measured == "final reward 470, 95% t interval [460.2, 479.8]");
  fs::remove_all(root);
  write_runs(root, "dqn-CartPole-v1", [](int, int seed) { return 400.0 + seed; });
  checks = evaluate_claims(inputs(root));
  CHECK(find(checks, "CartPole: DQN does not keep 500 on average").verdict == "holds");
  fs::remove_all(root);
  write_runs(root, "dqn-CartPole-v1", [](int, int seed) { return 490.0 + seed; });
  checks = evaluate_claims(inputs(root));
  CHECK(find(checks, "CartPole: DQN does not keep 500 on average").verdict == "does not hold");
  CHECK(find(checks, "MountainCar: MicaRL learns nothing (--envs 1").verdict == "not run");
  fs::remove_all(root);
}

TEST_CASE("C2 is judged on the paper's curves and like for like") {
  const std::string root = "build/test_claims_e";
  fs::remove_all(root);
  // MicaRL's training reward matches DQN's evaluation reward, but its own evaluation reward is
  // far lower: the paper's comparison holds, the like-for-like one does not.
  for (const std::string config : {"micarl-Acrobot-v1-n50-eta1", "dqn-Acrobot-v1"}) {
    fs::create_directories(root + "/runs/" + config);
    for (int seed = 1; seed <= 5; ++seed) {
      std::ofstream f(root + "/runs/" + config + "/seed" + std::to_string(seed) + ".csv");
      f << RunLog::header(RunSchema::micarl, false) << "\n";
      for (int row = 1; row <= 100; ++row)
        f << row << "," << row * 10000 << "," << -80 - seed << "," << (config[0] == 'm' ? -150 : -80 - seed)
          << ",1,0.5,0.01,10,1.0\n";
    }
  }
  const auto checks = evaluate_claims(inputs(root));
  CHECK(find(checks, "Acrobot-v1: MicaRL about as good as DQN (the paper's curves").verdict == "holds");
  CHECK(find(checks, "Acrobot-v1: MicaRL about as good as DQN (each one's evaluation reward").verdict == "does not hold");
  // eval_end, the like-for-like column of the re-made runs: not in these files, so not run, saying why.
  const ClaimCheck& end = find(checks, "Acrobot-v1: MicaRL about as good as DQN (like for like: eval_end");
  CHECK(end.verdict == "not run");
  CHECK(end.measured.find("5 of the 5 stored runs of dqn-Acrobot-v1 have no column eval_end yet") != std::string::npos);
  // Four of DQN's seeds re-made with it: one run is left, named in the singular.
  for (int seed = 2; seed <= 5; ++seed) {
    std::ofstream f(root + "/runs/dqn-Acrobot-v1/seed" + std::to_string(seed) + ".csv");
    f << RunLog::header(RunSchema::micarl, true) << "\n";
    for (int row = 1; row <= 100; ++row) f << row << "," << row * 10000 << "," << -80 - seed << "," << -80 - seed << ",1,0.5,0.01,10,1.0," << -80 - seed << "\n";
  }
  const auto later = evaluate_claims(inputs(root));
  const ClaimCheck& one = find(later, "Acrobot-v1: MicaRL about as good as DQN (like for like: eval_end");
  CHECK(one.measured.find("1 of the 5 stored runs of dqn-Acrobot-v1 has no column eval_end yet") != std::string::npos);
  // Welch's interval of a difference of means: MicaRL (-80 - seed) against A2C (missing): not run.
  CHECK(find(checks, "Acrobot-v1: MicaRL clearly better than A2C (the paper's").verdict == "not run");
  fs::remove_all(root);
}

TEST_CASE("the eval_end checks read the column by name once the runs have it") {
  // Runs with the column eval_end appended last (the re-made runs' layout). Until the strict
  // reader accepts that header, the test says so and stops; from then on it checks that the
  // like-for-like rows on eval_end are made, from that column alone.
  const std::string root = "build/test_claims_eval_end";
  fs::remove_all(root);
  // MicaRL's training and evaluation reward far below DQN's, its eval_end equal to DQN's.
  for (const std::string config : {"micarl-Acrobot-v1-n50-eta1", "dqn-Acrobot-v1", "a2c-Acrobot-v1"}) {
    const bool micarl = config[0] == 'm';
    fs::create_directories(root + "/runs/" + config);
    for (int seed = 1; seed <= 5; ++seed) {
      std::ofstream f(root + "/runs/" + config + "/seed" + std::to_string(seed) + ".csv");
      f << RunLog::header(micarl ? RunSchema::micarl : RunSchema::baseline) << ",eval_end\n";
      for (int row = 1; row <= 100; ++row) {
        const double level = config[0] == 'a' ? -150 : micarl ? -150 : -80;
        f << row << "," << row * 10000 << "," << level - seed << "," << level - seed << ",1,0.5,0.01,10,1.0"
          << (micarl ? "" : ",1,0.5,0.01") << "," << (config[0] == 'a' ? -150 : -80) - seed << "\n";
      }
    }
  }
  try {
    read_results(root + "/runs/dqn-Acrobot-v1/seed1.csv");
  } catch (const ResultsFileError& e) {
    MESSAGE("the results reader does not take eval_end yet (" << std::string(e.what()) << "): the eval_end rows stay not run");
    fs::remove_all(root);
    return;
  }
  const auto checks = evaluate_claims(inputs(root));
  CHECK(find(checks, "Acrobot-v1: MicaRL about as good as DQN (the paper's curves").verdict == "does not hold");
  CHECK(find(checks, "Acrobot-v1: MicaRL about as good as DQN (like for like: eval_end").verdict == "holds");
  CHECK(find(checks, "Acrobot-v1: MicaRL clearly better than A2C (like for like: eval_end").verdict == "holds");
  fs::remove_all(root);
}

TEST_CASE("an ablation makes a difference only when an interval of the difference excludes 0") {
  const std::string root = "build/test_claims_f";
  fs::remove_all(root);
  const auto noisy = [](double level) { return [=](int row, int seed) { return level + 3.0 * seed + (row % 2); }; };
  write_runs(root, "micarl-CartPole-v1-n10-eta0.1", noisy(400));
  write_runs(root, "micarl-CartPole-v1-n10-eta0.1-same", noisy(400));   // the same seeds again
  write_runs(root, "micarl-CartPole-v1-n10-eta0.1-better", noisy(450));  // 50 higher on every seed
  ClaimInputs in = inputs(root);
  in.ablations = {"micarl-CartPole-v1-n10-eta0.1:same", "micarl-CartPole-v1-n10-eta0.1:better",
                  "micarl-CartPole-v1-n10-eta0.1:missing"};
  const auto a = evaluate_ablations(in);
  REQUIRE(a.size() == 3);
  CHECK(a[0].verdict == "makes no difference at 5 seeds");
  CHECK(a[0].metrics[0].find("difference 0 [") != std::string::npos);  // each side resampled on its own
  CHECK(a[1].verdict == "makes a difference");
  CHECK(a[1].metrics[0].find("difference 50 [") != std::string::npos);
  CHECK(a[1].metrics[0].find("P(variant > default) 1 (**differs**)") != std::string::npos);
  CHECK(a[2].verdict == "not run");
  CHECK(a[2].metrics[0].find("micarl-CartPole-v1-n10-eta0.1-missing/seed{1,2,3,4,5}.csv") != std::string::npos);
  const std::string md = claims_markdown(evaluate_claims(in), a);
  CHECK(md.find("P(variant > default) 1 (**differs**) | 0.001 vs 0.001") != std::string::npos);
  CHECK(md.find("| **makes a difference** |") != std::string::npos);
  fs::remove_all(root);
}

TEST_CASE("the residual and entropy checks show the authors' own values when the anchors are stored") {
  const std::string root = "build/test_claims_g";
  fs::remove_all(root);
  write_runs(root, "micarl-CartPole-v1-n10-eta0.1", [](int, int) { return 500.0; });
  fs::create_directories(root + "/anchors/authors-code");
  for (int seed = 1; seed <= 2; ++seed) {
    std::ofstream f(root + "/anchors/authors-code/authors-cartpole-n10-eta0.1-seed" + std::to_string(seed) + ".csv");
    f << "iteration,steps,reward,loss,kl,entropy,seconds\n";
    for (int row = 1; row <= 20; ++row) f << row << "," << row * 10000 << ",500," << 0.01 * seed << ",0,0.6,1\n";
  }
  const auto checks = evaluate_claims(inputs(root));
  CHECK(find(checks, "Bellman residual falls").measured.find("the authors' code run on this machine: 0.015 [-0.04853, 0.07853] over their 2 seeds") !=
        std::string::npos);
  CHECK(find(checks, "entropy stays high").measured.find("the authors' code run on this machine: 0.6 [0.6, 0.6]") != std::string::npos);
  fs::remove_all(root);
}

#include "cli_helpers.hpp"

TEST_CASE("against the authors' code: seeds that learn MountainCar compared by Newcombe's interval, with their iterations") {
  const std::string root = "build/test_claims_authors";
  fs::remove_all(root);
  const std::string ours = sweep_config("MountainCar-v0", 10, "1", 64);
  // Ours: every seed learns from row 40 on.
  write_runs(root, ours, [](int row, int) { return row < 40 ? -200.0 : -150.0; });
  auto checks = evaluate_claims(inputs(root));
  const std::string what = "MountainCar n = 10, eta = 1 (the grid, E = 64): the authors' code learns";
  CHECK(find(checks, what).verdict == "not run");
  CHECK(find(checks, what).measured.find("authors-MountainCar-v0-n10-eta1") != std::string::npos);
  // None of theirs stored, one in progress: not run, and the row says how far that run is.
  const std::string their_dir = root + "/authors/authors-MountainCar-v0-n10-eta1";
  fs::create_directories(their_dir);
  std::ofstream(their_dir + "/seed3.checkpoint") << "x";
  std::ofstream(their_dir + "/seed3.progress") << "iterations_reached = 3\nreward = -200 -200 -200\n";
  const ClaimCheck early = find(evaluate_claims(inputs(root)), what);
  CHECK(early.verdict == "not run");
  CHECK(early.measured.find("authors-MountainCar-v0-n10-eta1/seed{1,11,100,1001,2999}.csv (make authors-runs); of theirs in "
                            "progress, not counted: seed 3 at iteration 3 (reward "
                            "-200 at its last row, never above -190 so far)") != std::string::npos);
  fs::remove(their_dir + "/seed3.checkpoint");
  fs::remove(their_dir + "/seed3.progress");
  // Theirs: five seeds (their grid's), none learns, one more in progress: 5 of 5 against 0 of 5 is
  // a difference Newcombe's interval decides.
  const std::string theirs = root + "/authors/authors-MountainCar-v0-n10-eta1";
  auto write_theirs = [&](int seed, double reward) {
    fs::create_directories(theirs);
    std::ofstream f(theirs + "/seed" + std::to_string(seed) + ".csv");
    f << "iteration,steps,reward,eval_reward,loss,entropy,kl,hidden,seconds\n";
    for (int row = 1; row <= 100; ++row) f << row << "," << row * 10000 << "," << reward << ",nan,0.001,0.99,0.001,10,1.0\n";
  };
  for (int seed : {1, 11, 100, 1001, 2999}) write_theirs(seed, -200);
  std::ofstream(theirs + "/seed7.checkpoint") << "x";
  checks = evaluate_claims(inputs(root));
  const ClaimCheck& c = find(checks, what);
  CHECK(c.verdict == "does not hold");
  CHECK(c.measured.find("difference of shares 1, 95% Newcombe") == 0);
  CHECK(c.measured.find("ours 5 of 5 (seed 1 from iteration 40, seed 2 from iteration 40") != std::string::npos);
  CHECK(c.measured.find("theirs 0 of 5 (seed 1 not, seed 11 not, seed 100 not, seed 1001 not, seed 2999 not)") != std::string::npos);
  CHECK(c.measured.find("; of theirs in progress, not counted: seed 7 (a checkpoint)") != std::string::npos);
  // A run in progress that keeps its rows so far is quoted with them, and still not counted.
  std::ofstream(theirs + "/seed7.progress") << "iterations_reached = 2\nreward = -200 -150\n";
  CHECK(find(evaluate_claims(inputs(root)), what).measured.find(
            "theirs 0 of 5 (seed 1 not, seed 11 not, seed 100 not, seed 1001 not, seed 2999 not); of theirs in "
            "progress, not counted: seed 7 at iteration 2 (reward -150 at its last row, above -190 from iteration 2)") !=
        std::string::npos);
  // Two of theirs learn: 5 of 5 against 2 of 5 is not decided either way.
  write_theirs(1, -120);
  write_theirs(11, -130);
  checks = evaluate_claims(inputs(root));
  CHECK(find(checks, what).verdict.rfind("inconclusive at 5 seeds", 0) == 0);
  CHECK(find(checks, what).measured.find("seed 11 from iteration 1") != std::string::npos);
  // The markdown table escapes the criterion's |theirs|, which would otherwise end a cell.
  const std::string md = claims_table_markdown(checks, {"A"});
  CHECK(md.find("/ \\|theirs\\|") != std::string::npos);
  CHECK(md.find("/ |theirs|") == std::string::npos);
  fs::remove_all(root);
}

TEST_CASE("against the authors' code: their planned seeds are wanted, and one stored seed already gives a provisional share") {
  const std::string root = "build/test_claims_authors_plan";
  fs::remove_all(root);
  // Ours at the paper's MountainCar setting: seeds 1 and 2 learn from row 60.
  write_runs(root, "micarl-MountainCar-v0-n50-eta0.1", [](int row, int seed) { return seed <= 2 && row >= 60 ? -120.0 : -200.0; });
  const std::string what = "MountainCar n = 50, eta = 0.1 (the paper's setting): the authors' code learns";
  const std::string theirs = root + "/authors/authors-MountainCar-v0-n50-eta0.1";
  fs::create_directories(theirs);
  {
    std::ofstream f(theirs + "/seed100.csv");
    f << "iteration,steps,reward,eval_reward,loss,entropy,kl,hidden,seconds\n";
    for (int row = 1; row <= 100; ++row) f << row << "," << row * 10000 << "," << (row >= 71 ? -110 : -200) << ",nan,0.001,0.99,0.001,50,1.0\n";
  }
  ClaimInputs in = inputs(root);
  REQUIRE(in.authors_seeds.at("authors-MountainCar-v0-n50-eta0.1") == std::vector<int>{1, 11, 100});
  const ClaimCheck one = find(evaluate_claims(in), what);
  // Ours 2 of 5 against theirs 1 of 1: Newcombe's interval on the one seed, provisional.
  CHECK(one.verdict.rfind("inconclusive at 5 against 1 seed (", 0) == 0);  // (both sizes named)
  CHECK(one.verdict.find("(provisional: 1 of 3 seeds)") != std::string::npos);
  CHECK(one.measured.find("difference of shares -0.6, 95% Newcombe") == 0);
  CHECK(one.measured.find("theirs 1 of 1 (seed 100 from iteration 71)") != std::string::npos);
  CHECK(one.measured.find("missing: " + theirs + "/seed{1,11}.csv (make authors-runs)") != std::string::npos);
  // Five against one is not the coverage table's five against five: the exact coverage there.
  CHECK(one.measured.find("Newcombe's exact coverage at 5 against 1 seed: at least 93.3") != std::string::npos);
  // Without a plan for the folder, its stored seeds are all that is wanted: the same share, final.
  in.authors_seeds.clear();
  const ClaimCheck unplanned = find(evaluate_claims(in), what);
  CHECK(unplanned.verdict.find("provisional") == std::string::npos);
  CHECK(unplanned.measured.find("theirs 1 of 1 (seed 100 from iteration 71)") != std::string::npos);
  // A check on a spread still needs two seeds: Acrobot's with one of its two planned stored.
  write_runs(root, "micarl-Acrobot-v1-n50-eta1", [](int, int seed) { return -80.0 - seed; });
  const std::string acrobot = root + "/authors/authors-Acrobot-v1-n50-eta1";
  fs::create_directories(acrobot);
  {
    std::ofstream f(acrobot + "/seed1.csv");
    f << "iteration,steps,reward,eval_reward,loss,entropy,kl,hidden,seconds\n";
    for (int row = 1; row <= 20; ++row) f << row << "," << row * 10000 << ",-80,nan,0.001,0.01,0.001,50,1.0\n";
  }
  const ClaimCheck welch = find(evaluate_claims(inputs(root)), "Acrobot n = 50, eta = 1: the authors' code reaches");
  CHECK(welch.verdict == "not run");
  CHECK(welch.measured.find("1 of 2 seeds stored; missing: " + acrobot + "/seed11.csv (make authors-runs)") == 0);
  // Both stored: five against two is not the coverage table's five against five, and the row
  // gives Welch's coverage at those sizes.
  {
    std::ofstream f(acrobot + "/seed11.csv");
    f << "iteration,steps,reward,eval_reward,loss,entropy,kl,hidden,seconds\n";
    for (int row = 1; row <= 20; ++row) f << row << "," << row * 10000 << ",-84,nan,0.001,0.01,0.001,50,1.0\n";
  }
  const ClaimCheck both = find(evaluate_claims(inputs(root)), "Acrobot n = 50, eta = 1: the authors' code reaches");
  CHECK(both.verdict != "not run");
  CHECK(both.measured.find("theirs -82 over 2 (Welch's interval of the difference over |their mean|); Welch's coverage of the difference at 5 "
                           "against 2 seeds (20000 pairs of normal samples): 93.") != std::string::npos);
  fs::remove_all(root);
}

TEST_CASE("the registry's authors_plan: a malformed entry is refused, naming it") {
  const std::string dir = "build/test_claims_plan";
  fs::create_directories(dir);
  std::string text;
  {
    std::ifstream f("configs/experiments.mk");
    for (std::string line; std::getline(f, line);) text += line.rfind("authors_plan = ", 0) == 0 ? "@PLAN@\n" : line + "\n";
  }
  REQUIRE(text.find("@PLAN@") != std::string::npos);
  for (const auto& [plan, message] : std::vector<std::pair<std::string, std::string>>{
           {"MountainCar-v0:50:0.1:100", "'MountainCar-v0:50:0.1:100': not five fields"},
           {"MountainCar-v0:50:0.1:100:1,x", "'x' is not a whole number"},
           {"MountainCar-v0:n50:0.1:100:1", "'n50' is not a whole number"},
           {"MountainCar-v0:50:0.1:100:1 MountainCar-v0:50:0.1:20:2", "authors-MountainCar-v0-n50-eta0.1 is planned twice"}}) {
    CAPTURE(plan);
    std::string t = text;
    t.replace(t.find("@PLAN@"), 6, "authors_plan = " + plan);
    std::ofstream(dir + "/r.mk") << t;
    ClaimInputs in;
    try {
      apply_registry(in, read_registry(dir + "/r.mk"));
      FAIL("accepted " << plan);
    } catch (const std::invalid_argument& e) {
      CHECK(std::string(e.what()).find(dir + "/r.mk: authors_plan entry") == 0);
      CHECK(std::string(e.what()).find(message) != std::string::npos);
    }
  }
  fs::remove_all(dir);
}

TEST_CASE("claims exits 2 and keeps the report when --results is wrong or --best names nothing stored") {
  const std::string root = "build/test_claims_cli";
  fs::remove_all(root);
  write_runs(root + "/results", "micarl-CartPole-v1-n10-eta0.1", [](int, int) { return 500.0; });
  { std::ofstream(root + "/claims.md") << "the stored report\n"; }
  { std::ofstream(root + "/a-file") << "x\n"; }
  const std::string good = "CartPole-v1=n10-eta0.1";
  const auto claims = [&](const std::string& results, const std::string& best) {
    return micarl::testing::run_shell("build/micarl claims --results " + results + " --out " + root + "/claims.md --best " +
                                      best + " >/dev/null 2>" + root + "/err");
  };
  for (const auto& [results, best, message] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {root + "/missing", good, "--results " + root + "/missing: No such file or directory"},
           {root + "/a-file", good, "is not a directory"},
           {root + "/results", "CartPole-v1=garbage", "--best takes ENV=nN-etaX (got 'CartPole-v1=garbage')"},
           {root + "/results", "CartPole-v1=n20-eta5", "no stored run of micarl-CartPole-v1-n20-eta5"},
           {root + "/results", "Nope-v0=n10-eta0.1", "unknown environment 'Nope-v0'"}}) {
    CAPTURE(best);
    CAPTURE(results);
    CHECK(claims(results, best) == 2);
    CHECK(micarl::testing::read_text(root + "/err").find(message) != std::string::npos);
    CHECK(micarl::testing::read_text(root + "/claims.md") == "the stored report\n");
  }
  fs::remove_all(root);
}

TEST_CASE("summarize --final: a row per stored configuration, a row per run, and a malformed run refused by name") {
  const std::string root = "build/test_final";
  fs::remove_all(root);
  write_runs(root, "micarl-CartPole-v1-n10-eta0.1", [](int, int seed) { return 400.0 + seed; });
  write_runs(root, "sweep/micarl-CartPole-v1-n10-eta5-E64", [](int, int) { return 100.0; }, 1e-3, 0.65, 1e-4, 1);
  const std::string command = "build/micarl summarize --final " + root + "/final.csv --seeds-out " + root +
                              "/seeds.csv --results " + root + " 2>" + root + "/err";
  REQUIRE(micarl::testing::run_shell(command) == 0);
  const std::string table = micarl::testing::read_text(root + "/final.csv");
  CHECK(table.rfind("config,runs,reward_mean,reward_median,reward_iqm,reward_ci_low,reward_ci_high,reward_iqm_ci_low,reward_iqm_ci_high,eval_reward_mean", 0) == 0);
  // Seeds 401..405: mean 403, median 403, IQM 403 (402, 403, 404).
  CHECK(table.find("\nmicarl-CartPole-v1-n10-eta0.1,5,403,403,403,") != std::string::npos);
  // One seed: no interval.
  CHECK(table.find("\nsweep/micarl-CartPole-v1-n10-eta5-E64,1,100,100,100,nan,nan,nan,nan,") != std::string::npos);
  const std::string seeds = micarl::testing::read_text(root + "/seeds.csv");
  CHECK(seeds.find("\nmicarl-CartPole-v1-n10-eta0.1,5,405,405,0.001,0.65,0.0001\n") != std::string::npos);
  // --seeds: only those seeds (the paper's five when more are stored); a configuration with none: no row.
  REQUIRE(micarl::testing::run_shell("build/micarl summarize --final " + root + "/final4.csv --seeds 2 3 4 --results " + root +
                                     " 2>" + root + "/err") == 0);
  const std::string four = micarl::testing::read_text(root + "/final4.csv");
  CHECK(four.find("\nmicarl-CartPole-v1-n10-eta0.1,3,403,403,403,") != std::string::npos);  // 402, 403, 404
  CHECK(four.find("sweep/") == std::string::npos);                                      // its one seed is 1
  CHECK(micarl::testing::run_shell("build/micarl summarize --final " + root + "/final0.csv --seeds 0 --results " + root +
                                   " 2>" + root + "/err") == 2);
  CHECK(micarl::testing::read_text(root + "/err").find("--seeds: 0 is not a seed") != std::string::npos);

  // --out: the mean curve's interval is the Student-t one (what BAND=ci shades): seeds 401..405
  // at every row, 403 +- t_{4, 0.975} * sqrt(2.5) / sqrt(5).
  std::string runs;
  for (int seed = 1; seed <= 5; ++seed) runs += " " + root + "/runs/micarl-CartPole-v1-n10-eta0.1/seed" + std::to_string(seed) + ".csv";
  REQUIRE(micarl::testing::run_shell("build/micarl summarize --out " + root + "/mean.csv" + runs + " >/dev/null") == 0);
  const ResultsTable mean = read_results(root + "/mean.csv", ResultsKind::mean);
  const double half = student_t_quantile(0.975, 4) * std::sqrt(2.5 / 5);
  CHECK(mean.values("reward_ci_low")[0] == doctest::Approx(403 - half).epsilon(1e-9));
  CHECK(mean.values("reward_ci_high")[99] == doctest::Approx(403 + half).epsilon(1e-9));
  CHECK(mean.values("loss_ci_low")[5] == doctest::Approx(0.001));  // constant over seeds: no width

  // --compare: X - Y and P(X > Y) of two configurations' final values (here one against itself).
  const std::string dir = root + "/runs/micarl-CartPole-v1-n10-eta0.1";
  REQUIRE(micarl::testing::run_shell("build/micarl summarize --compare " + dir + " " + dir + " >" + root + "/cmp") == 0);
  CHECK(micarl::testing::read_text(root + "/cmp").find("reward      X 403, Y 403 | X - Y 0 [") != std::string::npos);
  CHECK(micarl::testing::read_text(root + "/cmp").find("| P(X > Y) 0.5 [") != std::string::npos);
  CHECK(micarl::testing::run_shell("build/micarl summarize --compare " + dir + " 2>" + root + "/err") == 2);
  CHECK(micarl::testing::read_text(root + "/err").find("--compare takes two folders") != std::string::npos);

  { std::ofstream(root + "/runs/micarl-CartPole-v1-n10-eta0.1/seed3.csv") << "iteration,steps\n1,x\n"; }
  CHECK(micarl::testing::run_shell(command) == 2);
  CHECK(micarl::testing::read_text(root + "/err").find("seed3.csv:1: not the header of a run") != std::string::npos);
  CHECK(micarl::testing::read_text(root + "/final.csv") == table);  // the stored table is kept
  fs::remove_all(root);
}

#include "results/latex.hpp"

TEST_CASE("the LaTeX tables hold the claims report's rows, escaped") {
  CHECK(latex_text("50% of {a_b} & `--envs 1` is **bold**, x >= 1") ==
        "50\\% of \\{a\\_b\\} \\& \\texttt{-{}-envs 1} is \\textbf{bold}, x \\textgreater{}= 1");
  CHECK(latex_text("(--envs 1) and `--envs 1`") == "(-{}-envs 1) and \\texttt{-{}-envs 1}");  // no en dash ligature
  // A number and its unit stay on one line; other spaces after a number do not.
  CHECK(latex_text("15.5 min–24.3 min, 2 s, 600 MB, 5 seeds, 3 hold") == "15.5~min–\\allowbreak{}24.3~min, 2~s, 600~MB, 5 seeds, 3 hold");
  // A path and a list of seeds may break after their slashes and commas; prose's ", " and " / " as typed.
  CHECK(latex_text("results/runs/x/seed{6,7}.csv, a / b") ==
        "results/\\allowbreak{}runs/\\allowbreak{}x/\\allowbreak{}seed\\{6,\\allowbreak{}7\\}.csv, a / b");
  const std::string root = "build/test_claims_latex";
  fs::remove_all(root);
  write_runs(root, "micarl-CartPole-v1-n10-eta0.1", [](int, int seed) { return 495.0 + seed; });
  ClaimInputs in = inputs(root);
  in.ablations = {"micarl-CartPole-v1-n10-eta0.1:envs1"};
  const auto checks = evaluate_claims(in);
  const auto ablations = evaluate_ablations(in);
  const std::string tex = claims_latex(checks, ablations);
  for (const auto& c : checks) {
    CAPTURE(c.what);
    CHECK(tex.find(latex_text(c.what) + " & " + latex_text(c.criterion) + " & " + latex_text(c.measured) + " & \\textbf{" +
                   latex_text(c.verdict) + "} & " +
                   latex_text("**" + c.verdict10 + "**" + (c.measured10.empty() ? "" : ": " + c.measured10)) + " \\\\") !=
          std::string::npos);
  }
  // A bar in a cell (an absolute value): LaTeX's bar, not the Markdown table's escaped "\|".
  auto barred = checks;
  barred[0].measured10 = "ours 1 over 5 seeds (the difference over |their mean|)";
  barred[0].measured = "spread / |mean|";
  const std::string bars = claims_latex(barred, ablations);
  CHECK(bars.find("over \\textbar{}their mean\\textbar{})") != std::string::npos);
  CHECK(bars.find("spread / \\textbar{}mean\\textbar{}") != std::string::npos);
  CHECK(bars.find("\\textbackslash{}") == std::string::npos);
  // A pair not run (no envs1 runs here): its four cells are dashes, not its markdown's paths.
  REQUIRE(ablations[0].verdict == "not run");
  CHECK(tex.find(latex_text(ablations[0].choice) + " & " + latex_text(ablations[0].baseline) +
                 " & – & – & – & – & \\textbf{not run} \\\\") != std::string::npos);
  // A pair run: each cell LaTeX-escaped (its "%" and "_" would otherwise break the article).
  write_runs(root, "micarl-CartPole-v1-n10-eta0.1-envs1", [](int, int seed) { return 490.0 + seed; });
  const auto run = evaluate_ablations(in);
  REQUIRE(run[0].verdict != "not run");
  const std::string tex_run = claims_latex(checks, run);
  CHECK(tex_run.find(latex_text(run[0].baseline) + " & " + latex_text(run[0].metrics[0]) + " & " + latex_text(run[0].metrics[1]) +
                     " & " + latex_text(run[0].metrics[2]) + " & " + latex_text(run[0].wall_time) + " & ") != std::string::npos);
  fs::remove_all(root);
}

TEST_CASE("markdown_table_latex: each table of a report block a longtable, its text escaped, lines of text kept") {
  const std::string md = "| runs of | total |\n|---|---|\n| `a_b` | 5 s |\n| **all** | 1 ± 2 |\n\nCPU: X & Y.\n\n| c |\n|---|\n| 3 |\n";
  CHECK(markdown_table_latex(md) ==
        "\\begin{longtable}{@{}>{\\raggedright\\arraybackslash}p{\\dimexpr 0.250\\linewidth-2\\tabcolsep\\relax}"
        ">{\\raggedright\\arraybackslash}p{\\dimexpr 0.750\\linewidth-2\\tabcolsep\\relax}@{}}\n"
        "\\toprule runs of & total \\\\ \\midrule\\endhead\n"
        "\\texttt{a\\_b} & 5~s \\\\\n"
        "\\textbf{all} & 1 ± 2 \\\\\n"
        "\\bottomrule\n\\end{longtable}\n"
        "CPU: X \\& Y.\n"
        "\\begin{longtable}{@{}>{\\raggedright\\arraybackslash}p{\\dimexpr 1.000\\linewidth-2\\tabcolsep\\relax}@{}}\n"
        "\\toprule c \\\\ \\midrule\\endhead\n"
        "3 \\\\\n"
        "\\bottomrule\n\\end{longtable}\n");
  // A cell's escaped bars (an absolute value, |x|) are bars again, not cell ends.
  CHECK(markdown_table_latex("| a | b |\n|---|---|\n| (y - x) / \\|x\\| | 1 |\n").find("(y - x) / \\textbar{}x\\textbar{} & 1") !=
        std::string::npos);
}

namespace {

// Five seeds of a run of `rows` rows whose reward and loss follow reward(row, seed) and
// loss(row, seed), with its settings record (env, n, fan-in) beside each seed.
template <class Reward, class Loss>
void write_long(const std::string& root, const std::string& config, const std::string& env, int n, const std::string& fan_in,
                int rows, Reward&& reward, Loss&& loss) {
  fs::create_directories(root + "/runs/" + config);
  for (int seed = 1; seed <= 5; ++seed) {
    const std::string stem = root + "/runs/" + config + "/seed" + std::to_string(seed);
    std::ofstream f(stem + ".csv");
    f << RunLog::header(RunSchema::micarl, false) << "\n";
    for (int row = 1; row <= rows; ++row)
      f << row << "," << row * 10000 << "," << reward(row, seed) << "," << reward(row, seed) << "," << loss(row, seed)
        << ",0.9," << (row == 1 ? 0.1 : 1e-4) << ",10,1.0\n";
    std::ofstream(stem + ".settings") << "# The settings of this run\nseed=" << seed << "\nenv=" << env << "\nn=" << n
                                      << "\nfan-in=" << fan_in << "\niterations=" << rows << "\n";
  }
}

}  // namespace

TEST_CASE("the longer runs: the fan-in rule checked from the runs' settings, and each environment's question") {
  const std::string root = "build/test_claims_long";
  fs::remove_all(root);
  const std::string acrobot = "micarl-Acrobot-v1-n50-eta1", mc = "micarl-MountainCar-v0-n50-eta0.1",
                    cartpole = "micarl-CartPole-v1-n10-eta0.1";
  const auto flat = [](double level) { return [=](int row, int seed) { return level + 3.0 * seed + (row % 2); }; };
  const auto constant = [](double v) { return [=](int, int) { return v; }; };
  // Acrobot: one block (fan50) differs from the full cascade, four (fan200) do not: the rule picks four.
  write_long(root, acrobot, "Acrobot-v1", 50, "all", 100, flat(-72), constant(1.6));
  write_long(root, acrobot + "-fan50", "Acrobot-v1", 50, "50", 100, flat(-82), constant(2.3));
  write_long(root, acrobot + "-fan200", "Acrobot-v1", 50, "200", 100, flat(-72), constant(1.6));
  // Its longer run: the loss halves after row 100 (1.6 to 0.8, a little spread over seeds), the reward rises by 5.
  write_long(root, acrobot + "-fan200-long", "Acrobot-v1", 50, "200", 300,
             [](int row, int seed) { return (row > 100 ? -67.0 : -72.0) + seed; },
             [](int row, int seed) { return (row > 100 ? 0.8 : 1.6) + 0.01 * seed; });
  // MountainCar: neither fan-in differs (the rule keeps one block); 3 of 5 longer seeds learn after row 150.
  write_long(root, mc, "MountainCar-v0", 50, "all", 100, constant(-200), constant(0.1));
  write_long(root, mc + "-fan50", "MountainCar-v0", 50, "50", 100, constant(-200), constant(0.1));
  write_long(root, mc + "-fan200", "MountainCar-v0", 50, "200", 100, constant(-200), constant(0.1));
  write_long(root, mc + "-fan50-long", "MountainCar-v0", 50, "50", 300,
             [](int row, int seed) { return seed <= 3 && row > 150 ? -120.0 : -200.0; }, constant(0.1));
  // CartPole: no comparison stored (the rule cannot be applied); the longer run stays at 500.
  write_long(root, cartpole, "CartPole-v1", 10, "all", 100, constant(500), constant(0.05));
  write_long(root, cartpole + "-fan10-long", "CartPole-v1", 10, "10", 300, constant(500), constant(0.05));

  ClaimInputs in = inputs(root);
  in.fan_in_pairs = {acrobot + ":fan50", acrobot + ":fan200", mc + ":fan50", mc + ":fan200"};
  // (long_asks: the registry's, residual for Acrobot, learns for MountainCar, keeps-500 for CartPole)
  in.long_runs = {{"Acrobot-v1", {acrobot + ":fan200-long"}}, {"MountainCar-v0", {mc + ":fan50-long"}},
                  {"CartPole-v1", {cartpole + ":fan10-long"}}};
  auto checks = evaluate_claims(in);
  const ClaimCheck& rule = find(checks, "Acrobot micarl-Acrobot-v1-n50-eta1-fan200-long: its fan-in is the rule");
  CHECK(rule.claim == "L");
  CHECK(rule.verdict == "holds");
  CHECK(rule.measured.find("the rule picks 4") != std::string::npos);
  CHECK(rule.verdict10 == "not run (the longer runs are planned for seeds 1-5 only)");
  const ClaimCheck& residual = find(checks, "Acrobot micarl-Acrobot-v1-n50-eta1-fan200-long: the Bellman residual falls");
  CHECK(residual.verdict == "holds");
  CHECK(residual.measured.find("change of loss -0.8, 95% t interval") == 0);
  CHECK(find(checks, "fan200-long: the return improves").verdict == "holds");
  CHECK(find(checks, "MountainCar micarl-MountainCar-v0-n50-eta0.1-fan50-long: its fan-in is the rule").verdict == "holds");
  const ClaimCheck& learns = find(checks, "fan50-long: MicaRL learns given");
  CHECK(learns.verdict.rfind("inconclusive at 5 seeds", 0) == 0);
  CHECK(learns.measured.find("3 of 5 seeds") != std::string::npos);
  CHECK(learns.measured.find("seed 1 from iteration 151") != std::string::npos);
  CHECK(learns.measured.find("at 1M steps (rows 91-100) 0 of 5; the 1M-step full cascade 0 of 5") != std::string::npos);
  CHECK(find(checks, "fan10-long: its fan-in is the rule").verdict == "not run");
  // MountainCar at n = 10 has no comparison of its own: it takes n = 50's, counted in blocks
  // (one block of 10 units holds, four blocks of 10 units do not).
  const std::string mc10 = "micarl-MountainCar-v0-n10-eta0.1";
  write_long(root, mc10, "MountainCar-v0", 10, "all", 100, constant(-200), constant(0.1));
  write_long(root, mc10 + "-fan10-long", "MountainCar-v0", 10, "10", 300, constant(-200), constant(0.1));
  write_long(root, mc10 + "-fan40-long", "MountainCar-v0", 10, "40", 300, constant(-200), constant(0.1));
  in.long_runs["MountainCar-v0"] = {mc + ":fan50-long", mc10 + ":fan10-long", mc10 + ":fan40-long"};
  checks = evaluate_claims(in);
  const ClaimCheck& mc10_rule = find(checks, "MountainCar micarl-MountainCar-v0-n10-eta0.1-fan10-long: its fan-in is the rule");
  CHECK(mc10_rule.verdict == "holds");
  CHECK(mc10_rule.measured.find("one block (" + mc + ":fan50) makes no difference") != std::string::npos);
  CHECK(find(checks, "MountainCar micarl-MountainCar-v0-n10-eta0.1-fan40-long: its fan-in is the rule").verdict == "does not hold");
  in.long_runs["MountainCar-v0"] = {mc + ":fan50-long"};
  checks = evaluate_claims(in);
  // A run in progress has its settings record before its results: it is not read.
  write_long(root, acrobot + "-fan50-long", "Acrobot-v1", 50, "50", 300, constant(-70), constant(1.0));
  for (int seed = 1; seed <= 5; ++seed) fs::remove(root + "/runs/" + acrobot + "-fan50-long/seed" + std::to_string(seed) + ".csv");
  in.long_runs["Acrobot-v1"].push_back(acrobot + ":fan50-long");
  checks = evaluate_claims(in);
  CHECK(find(checks, "Acrobot micarl-Acrobot-v1-n50-eta1-fan50-long: its fan-in is the rule").verdict == "not run");
  in.long_runs["Acrobot-v1"].pop_back();
  CHECK(find(checks, "fan10-long: keeps 500").verdict == "holds");
  CHECK(find(checks, "fan10-long: does not fall back").verdict == "holds");
  // With seeds 6-10 of the 1M-step side stored, a longer run's check is still not made at ten seeds.
  write_runs(root, "micarl-CartPole-v1-n10-eta0.1", [](int, int) { return 500.0; }, 1e-3, 0.65, 1e-4, 10);
  checks = evaluate_claims(in);
  CHECK(find(checks, "fan10-long: keeps 500").verdict == "holds");
  CHECK(find(checks, "fan10-long: keeps 500").verdict10 == "not run (the longer runs are planned for seeds 1-5 only)");
  CHECK(find(checks, "fan10-long: keeps 500").measured10.empty());
  // The summary counts the paper's checks apart from these.
  CHECK(verdict_summary(checks).find(". Beyond the paper, the longer runs (L): ") != std::string::npos);
  // Each count's verb agrees with it: one holds, two are inconclusive.
  std::vector<ClaimCheck> few(4);
  for (auto& c : few) c.claim = "L";
  few[0].verdict = "holds";
  few[1].verdict = few[2].verdict = "inconclusive at 5 seeds (provisional: 4 of 5 seeds)";
  few[3].verdict = "not run";
  CHECK(verdict_summary(few).find("the longer runs (L): 1 holds, 0 do not hold, 2 are inconclusive, 1 not run; "
                                  "2 of these verdicts are provisional") != std::string::npos);
  few[2].verdict = "does not hold";
  few[0].claim = "C1";
  CHECK(verdict_summary(few).find("At seeds 1-5 (the paper's): 1 check holds, 0 do not hold") != std::string::npos);
  CHECK(verdict_summary(few).find("(L): 0 hold, 1 does not hold, 1 is inconclusive, 1 not run; 1 of these verdicts is provisional") !=
        std::string::npos);

  // A longer run whose fan-in is not the rule's: one block where the rule picks four.
  write_long(root, acrobot + "-fan200-long", "Acrobot-v1", 50, "50", 300, constant(-70), constant(1.0));
  checks = evaluate_claims(in);
  CHECK(find(checks, "fan200-long: its fan-in is the rule").verdict == "does not hold");
  // Where one block makes a difference, a comparison of four with seeds missing cannot apply the
  // rule yet; where one block makes none, it decides alone (MountainCar's four blocks missing).
  fs::remove(root + "/runs/" + acrobot + "-fan200/seed5.csv");
  fs::remove(root + "/runs/" + mc + "-fan200/seed5.csv");
  checks = evaluate_claims(in);
  CHECK(find(checks, "fan200-long: its fan-in is the rule").verdict == "not run");
  CHECK(find(checks, "fan200-long: its fan-in is the rule").measured.find("four blocks is not complete") != std::string::npos);
  CHECK(find(checks, "fan50-long: its fan-in is the rule").verdict == "holds");
  CHECK(find(checks, "fan50-long: its fan-in is the rule").measured.find("makes no difference at 5 seeds: the rule picks 1") !=
        std::string::npos);
  fs::remove_all(root);
}

namespace {
// A scratch copy of the article's inputs that paper/blocks.sh reads besides claims.tex (minimal
// ones), under `paper`, with `reproduce` as its REPRODUCE.md; `root` (the runs) emptied too.
// The final-value tables' configurations, as make paper passes them (any will do here).
const std::string kFinals = "FINALS_zoom=micarl-CartPole-v1-n10-eta0.1 FINALS_others=micarl-CartPole-v1-n10-eta0.1 "
                            "FINALS_n=micarl-CartPole-v1-n10-eta0.1 ";
void blocks_scratch(const std::string& paper, const std::string& root, const std::string& reproduce) {
  fs::remove_all(root);
  fs::remove_all(paper);
  for (const char* d : {"/paper/generated", "/configs", "/results/runs/sweep"}) fs::create_directories(paper + d);
  fs::copy_file("paper/blocks.sh", paper + "/paper/blocks.sh");
  fs::copy_file("configs/experiments.mk", paper + "/configs/experiments.mk");
  std::ofstream(paper + "/configs/x.ini") << "n = 5\n";
  std::ofstream(paper + "/paper/settings.md") << "| setting | value |\n|---|---|\n| n | 5 |\n";
  std::ofstream(paper + "/REPRODUCE.md") << reproduce;
  std::ofstream(paper + "/results/final.csv") << "config,runs\n";
  std::ofstream(paper + "/results/final_seeds.csv") << "config,seed\n";
}
}  // namespace

// paper/blocks.sh reads the article's MountainCar sentences (\learns, \learnsfrom, \theirended,
// \inprogress) out of the rows A as claims_latex writes them: the script run on the real renderer's
// output, at each stage of their runs, so that a change to a row's wording cannot silently turn the
// article's sentences into "??" or into a wrong count.
TEST_CASE("paper/blocks.sh: the article's sentences on their MountainCar n = 50 runs, from the rows A as rendered") {
  const std::string root = "build/test_blocks_results", paper = "build/test_blocks";
  blocks_scratch(paper, root, "nothing generated\n");

  // Ours at the paper's setting: seeds 1 and 2 of 5 learn, from rows 68 and 69.
  write_runs(root, "micarl-MountainCar-v0-n50-eta0.1",
             [](int row, int seed) { return (seed == 1 && row >= 68) || (seed == 2 && row >= 69) ? -150.0 : -200.0; });
  const std::string theirs = root + "/authors/authors-MountainCar-v0-n50-eta0.1";
  fs::create_directories(theirs);
  auto write_theirs = [&](int seed, int learns_from) {
    std::ofstream f(theirs + "/seed" + std::to_string(seed) + ".csv");
    f << "iteration,steps,reward,eval_reward,loss,entropy,kl,hidden,seconds\n";
    for (int row = 1; row <= 100; ++row)
      f << row << "," << row * 10000 << "," << (learns_from && row >= learns_from ? -150 : -200) << ",nan,0.001,0.99,0.001,50,1.0\n";
  };
  // The four macros of the n = 50 setting, as blocks.sh defines them from the rendered rows.
  auto macros = [&] {
    std::ofstream(paper + "/paper/generated/claims.tex") << claims_latex(evaluate_claims(inputs(root)));
    REQUIRE(testing::run_shell(kFinals + paper + "/paper/blocks.sh > " + paper + "/out 2>&1") == 0);
    std::map<std::string, std::string> found;
    for (const auto& line : testing::read_lines(paper + "/paper/generated/blocks.tex"))
      for (const std::string name : {"learns:ours", "learns:theirs", "learnsfrom:ours", "learnsfrom:theirs", "theirended", "inprogress"}) {
        const std::string head = "\\expandafter\\def\\csname " + name + ":n50-eta0.1\\endcsname{";
        if (line.rfind(head, 0) == 0 && line.back() == '}') found[name] = line.substr(head.size(), line.size() - head.size() - 1);
      }
    return found;
  };

  // None of theirs has ended; seed 100 is at iteration 3.
  std::ofstream(theirs + "/seed100.progress") << "iterations_reached = 3\nreward = -200 -200 -200\n";
  auto m = macros();
  CHECK(m["learns:ours"] == "not compared yet");  // (the row is not run: it quotes neither side)
  CHECK(m["learnsfrom:ours"] == "none");
  CHECK(m["learns:theirs"] == "none stored");
  CHECK(m["learnsfrom:theirs"] == "none");
  CHECK(m["theirended"] == "none of their runs there has ended yet");
  CHECK(m["inprogress"] == "seed 100 at iteration 3 (reward -200 at its last row, never above -190 so far)");

  // Seed 100 has ended and learns from iteration 71; seed 1 is at iteration 5 (a provisional row:
  // the words after the runs in progress are not part of \inprogress).
  fs::remove(theirs + "/seed100.progress");
  write_theirs(100, 71);
  std::ofstream(theirs + "/seed1.progress") << "iterations_reached = 5\nreward = -200 -200 -200 -200 -200\n";
  m = macros();
  CHECK(m["learns:ours"] == "2 of 5");
  CHECK(m["learnsfrom:ours"] == "68--69");
  CHECK(m["learns:theirs"] == "1 of 1");
  CHECK(m["learnsfrom:theirs"] == "71");
  CHECK(m["theirended"] == "their one run there that has ended learns (first above $-190$ at iteration 71)");
  CHECK(m["inprogress"] == "seed 1 at iteration 5 (reward -200 at its last row, never above -190 so far)");

  // The one ended run does not learn.
  write_theirs(100, 0);
  CHECK(macros()["theirended"] == "their one run there that has ended does not learn");

  // Two ended, neither learns.
  write_theirs(1, 0);
  CHECK(macros()["theirended"] == "none of their 2 runs there that have ended learns");

  // All three ended, two learn (from iterations 71 and 80): nothing in progress.
  fs::remove(theirs + "/seed1.progress");
  write_theirs(1, 80);
  write_theirs(11, 0);
  write_theirs(100, 71);
  m = macros();
  CHECK(m["learns:theirs"] == "2 of 3");
  CHECK(m["learnsfrom:theirs"] == "71--80");
  CHECK(m["theirended"] == "of their 3 runs there that have ended, 2 learn (first above $-190$ at iterations 71--80)");
  CHECK(m["inprogress"] == "none");
  fs::remove_all(root);
  fs::remove_all(paper);
}

// paper/blocks.sh reads the article's sentences on the longer runs (\longverdict, \longmeasured,
// \longfull, \longcount) out of the rows L as claims_latex writes them, so that a change of a row's
// wording cannot silently turn them into "??" or a wrong count.
TEST_CASE("paper/blocks.sh: the article's sentences on the longer runs, from the rows L as rendered") {
  const std::string root = "build/test_blocks_long_results", paper = "build/test_blocks_long";
  blocks_scratch(paper, root, "nothing generated\n");
  const std::string acrobot = "micarl-Acrobot-v1-n50-eta1", mc = "micarl-MountainCar-v0-n50-eta0.1";
  const auto constant = [](double v) { return [=](int, int) { return v; }; };
  write_long(root, acrobot, "Acrobot-v1", 50, "all", 100, constant(-72), constant(1.6));
  write_long(root, acrobot + "-fan200-long", "Acrobot-v1", 50, "200", 300,
             [](int row, int seed) { return (row > 100 ? -67.0 : -72.0) + seed; },
             [](int row, int seed) { return (row > 100 ? 0.8 : 1.6) + 0.01 * seed; });
  // MountainCar: 3 of 5 longer seeds learn after row 150; 2 of the full cascade's 1M-step seeds learn.
  write_long(root, mc, "MountainCar-v0", 50, "all", 100, [](int row, int seed) { return seed <= 2 && row > 80 ? -150.0 : -200.0; },
             constant(0.1));
  write_long(root, mc + "-fan50-long", "MountainCar-v0", 50, "50", 300,
             [](int row, int seed) { return seed <= 3 && row > 150 ? -120.0 : -200.0; }, constant(0.1));
  ClaimInputs in = inputs(root);
  in.long_runs = {{"Acrobot-v1", {acrobot + ":fan200-long"}}, {"MountainCar-v0", {mc + ":fan50-long"}}};
  auto macros = [&] {
    std::ofstream(paper + "/paper/generated/claims.tex") << claims_latex(evaluate_claims(in));
    REQUIRE(testing::run_shell(kFinals + paper + "/paper/blocks.sh > " + paper + "/out 2>&1") == 0);
    std::map<std::string, std::string> found;
    for (const auto& line : testing::read_lines(paper + "/paper/generated/blocks.tex")) {
      const std::string head = "\\expandafter\\def\\csname long";
      if (line.rfind(head, 0) != 0 || line.back() != '}') continue;
      const auto end = line.find("\\endcsname{");
      found[line.substr(head.size(), end - head.size())] = line.substr(end + 11, line.size() - end - 12);
    }
    return found;
  };
  auto m = macros();
  CHECK(m["verdict:Acrobot-n50:residual"] == "holds");
  CHECK(m["measured:Acrobot-n50:residual"].rfind("change of loss -0.8, 95\\% t interval [", 0) == 0);
  CHECK(m["measured:Acrobot-n50:residual"].find(';') == std::string::npos);
  CHECK(m["full:Acrobot-n50:residual"] == "1.6");
  CHECK(m["verdict:Acrobot-n50:return"] == "holds");
  CHECK(m["full:Acrobot-n50:return"] == "-72");
  CHECK(m["count:MountainCar-n50:learns"] == "3 of 5 seeds");
  CHECK(m["full:MountainCar-n50:learns"] == "2 of 5");
  CHECK(m["verdict:MountainCar-n50:learns"] == "inconclusive at 5 seeds");  // (without "K seeds would decide it")
  CHECK(m["measured:MountainCar-n50:learns"].rfind("share of seeds 0.6, 95\\% exact (Clopper-Pearson) interval [", 0) == 0);
  // One seed missing is named as its file, without the braces of a list.
  fs::remove(root + "/runs/" + acrobot + "-fan200-long/seed5.csv");
  CHECK(find(evaluate_claims(in), "fan200-long: the Bellman residual falls").measured.find("missing: " + root + "/runs/" + acrobot +
                                                                                          "-fan200-long/seed5.csv") != std::string::npos);
  // A provisional row keeps its mark; a row not run is "not run".
  for (int seed = 4; seed <= 5; ++seed) fs::remove(root + "/runs/" + acrobot + "-fan200-long/seed" + std::to_string(seed) + ".csv");
  m = macros();
  CHECK(m["verdict:Acrobot-n50:residual"] == "holds (provisional: 3 of 5 seeds)");
  for (int seed = 1; seed <= 3; ++seed) fs::remove(root + "/runs/" + acrobot + "-fan200-long/seed" + std::to_string(seed) + ".csv");
  m = macros();
  CHECK(m["verdict:Acrobot-n50:residual"].rfind("not run", 0) == 0);
  fs::remove_all(root);
  fs::remove_all(paper);
}

TEST_CASE("verdict_kind: a verdict's kind, as the summary counts it and the report's change tables compare it") {
  CHECK(verdict_kind("holds") == "holds");
  CHECK(verdict_kind("holds (provisional: 2 of 3 seeds)") == "holds");
  CHECK(verdict_kind("does not hold") == "does not hold");
  CHECK(verdict_kind("inconclusive (decided at about 12 seeds)") == "inconclusive");
  CHECK(verdict_kind("not run (missing: results/runs/x/seed1.csv)") == "not run");
  CHECK(verdict_kind("") == "not run");
  // The summary counts by the same kinds: one of each, and one provisional.
  ClaimCheck c;
  std::vector<ClaimCheck> checks;
  for (const char* v : {"holds", "does not hold (provisional: 2 of 3 seeds)", "inconclusive", "not run"}) {
    c.verdict = v;
    c.verdict10 = "not run";
    checks.push_back(c);
  }
  CHECK(verdict_summary(checks).find("1 check holds, 1 does not hold, 1 is inconclusive, 1 not run; 1 of these verdicts is provisional") !=
        std::string::npos);
}

// \coveragetable: REPRODUCE.md's coverage block (a table at five seeds and one at ten, each with its
// legend) as one longtable per table, each after its caption's hook (its seeds and its rank), its
// header ruled off and its legend after it.
namespace {
bool legend_order_ok(size_t a, size_t b, size_t c) { return a != std::string::npos && a < b && b < c; }
}  // namespace
TEST_CASE("paper/blocks.sh: the coverage study's tables, one longtable each, each legend after its own table") {
  const std::string root = "build/test_blocks_coverage_results", paper = "build/test_blocks_coverage";
  blocks_scratch(paper, root,
                 "text\n<!-- begin generated: coverage -->\n"
                 "| 95% interval, 5 seeds | a | b | c |\n|---|---|---|---|\n| t | 95.5% | 81% | – |\n\nLegend five.\n\n"
                 "| 95% interval, 10 seeds | a | b | c |\n|---|---|---|---|\n| t | 94.7% | 84% | – |\n\nLegend ten.\n"
                 "<!-- end generated -->\nmore text\n");
  write_runs(root, "micarl-CartPole-v1-n10-eta0.1", [](int, int) { return 500.0; });
  std::ofstream(paper + "/paper/generated/claims.tex") << claims_latex(evaluate_claims(inputs(root)));
  // Without the final-value tables' configurations (make paper passes them): exit 2, the variable named.
  CHECK(testing::run_shell("FINALS_zoom= " + paper + "/paper/blocks.sh > " + paper + "/out 2>&1") == 2);
  CHECK(testing::read_text(paper + "/out").find("FINALS_zoom is not set") != std::string::npos);
  REQUIRE(testing::run_shell(kFinals + paper + "/paper/blocks.sh > " + paper + "/out 2>&1") == 0);
  const std::string tex = testing::read_text(paper + "/paper/generated/blocks.tex");
  const size_t at = tex.find("\\newcommand{\\coveragetable}{%");
  REQUIRE(at != std::string::npos);
  const std::string table = tex.substr(at, tex.find("\n}\n", at) - at);
  CAPTURE(table);
  const size_t caption5 = table.find("\\coveragecaption{5}{1}\n\\uncaptioned{\\begin{longtable}");
  const size_t caption10 = table.find("\\coveragecaption{10}{2}\n\\uncaptioned{\\begin{longtable}");
  CHECK(caption5 != std::string::npos);
  CHECK(caption10 != std::string::npos);
  CHECK(legend_order_ok(caption5, table.find("Legend five."), caption10));
  const size_t first = table.find("\\toprule 95\\% interval, 5 seeds & a & b & c \\\\ \\midrule\nt & 95.5\\% & 81\\% & – \\\\\n\\bottomrule");
  const size_t legend5 = table.find("Legend five.");
  const size_t second = table.find("\\toprule 95\\% interval, 10 seeds & a & b & c \\\\ \\midrule\nt & 94.7\\% & 84\\% & – \\\\\n\\bottomrule");
  const size_t legend10 = table.find("Legend ten.");
  CHECK(first != std::string::npos);
  CHECK(second != std::string::npos);
  CHECK(first < legend5);
  CHECK(legend5 < second);
  CHECK(second < legend10);
  CHECK(legend10 != std::string::npos);
  fs::remove_all(root);
  fs::remove_all(paper);
}
