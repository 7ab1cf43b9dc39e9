// The claim verdicts, on a hand-made results tree whose answers are known.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <tuple>

#include "claims.hpp"
#include "run_log.hpp"

using namespace micarl;
namespace fs = std::filesystem;

namespace {

// Five seeds of CONFIG whose reward (or eval_reward) follows reward(row, seed).
template <class Reward>
void write_runs(const std::string& root, const std::string& config, Reward&& reward, double loss = 1e-3,
                double entropy = 0.65, double kl = 1e-4, int seeds = 5) {
  fs::create_directories(root + "/runs/" + config);
  for (int seed = 1; seed <= seeds; ++seed) {
    std::ofstream f(root + "/runs/" + config + "/seed" + std::to_string(seed) + ".csv");
    f << RunLog::header() << "\n";
    for (int row = 1; row <= 100; ++row) {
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

ClaimInputs inputs(const std::string& root) {
  ClaimInputs in;
  in.results_dir = root;
  in.best = {{"CartPole-v1", "n10-eta0.1"}, {"Acrobot-v1", "n50-eta1"}, {"Pendulum-v1", "n50-eta0.1"},
             {"MountainCar-v0", "n50-eta0.1"}};
  return in;
}

}  // namespace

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
  CHECK(find(checks, "DQN reaches 500 at times").verdict == "holds");
  CHECK(find(checks, "A2C reaches 500 at times").verdict == "not run");
  CHECK(find(checks, "A2C reaches 500 at times").measured.find("a2c-CartPole-v1/seed{1,2,3,4,5}.csv") != std::string::npos);
  CHECK(find(checks, "more sensitive to eta").verdict == "not run");

  fs::remove_all(root);
  write_runs(root, "micarl-CartPole-v1-n10-eta0.1", [](int row, int) { return row < 50 ? 500.0 : 300.0; }, 0.5, 0.2);
  checks = evaluate_claims(inputs(root));
  CHECK(find(checks, "reaches 500 after a brief phase").verdict == "does not hold");
  CHECK(find(checks, "Bellman residual falls").verdict == "does not hold");
  CHECK(find(checks, "entropy stays high").verdict == "does not hold");
  fs::remove_all(root);
}

TEST_CASE("claim C3: a flat -200 MicaRL with uniform policy holds; a learning DQN holds") {
  const std::string root = "build/test_claims_b";
  fs::remove_all(root);
  write_runs(root, "micarl-MountainCar-v0-n50-eta0.1", [](int, int) { return -200.0; }, 1e-4, 0.99);
  write_runs(root, "dqn-MountainCar-v0", [](int row, int) { return row < 30 ? -200.0 : -130.0; });
  write_runs(root, "a2c-MountainCar-v0", [](int, int) { return -150.0; });
  const auto checks = evaluate_claims(inputs(root));
  CHECK(find(checks, "MountainCar: MicaRL learns nothing").verdict == "holds");
  CHECK(find(checks, "MountainCar: DQN does learn").verdict == "holds");
  CHECK(find(checks, "MountainCar: A2C learns nothing").verdict == "does not hold");
  const std::string md = claims_markdown(checks);
  CHECK(md.find("| C3 | MountainCar: DQN does learn |") != std::string::npos);
  fs::remove_all(root);
}

TEST_CASE("a check on some of the seeds only is marked provisional, with how many it rests on") {
  const std::string root = "build/test_claims_c";
  fs::remove_all(root);
  write_runs(root, "micarl-MountainCar-v0-n50-eta0.1", [](int, int) { return -200.0; }, 1e-4, 0.99, 1e-4, 2);
  const auto checks = evaluate_claims(inputs(root));
  const ClaimCheck& c = find(checks, "MountainCar: MicaRL learns nothing");
  CHECK(c.verdict == "holds (provisional: 2 of 5 seeds)");
  CHECK(c.measured.find("seed{3,4,5}.csv") != std::string::npos);
  // C3 and the n = 50 residual check of C4 both rest on this configuration.
  CHECK(claims_markdown(checks).find("2 have a provisional verdict") != std::string::npos);
  fs::remove_all(root);
}

#include "cli_helpers.hpp"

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
