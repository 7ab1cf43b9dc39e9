// `micarl train --algo dqn|a2c` end to end: the results file, determinism, config files, errors.
// Runs build/micarl (built by `make test`) on short schedules.
#include <doctest/doctest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_helpers.hpp"
#include "io/run_log.hpp"

namespace {

using namespace micarl::testing;

int run(const std::string& args) { return run_trainer(args, "/dev/null", "build/test_baselines_cli.err"); }

const std::string kShortDqn = "--algo dqn --env CartPole-v1 --steps 3000 --row-steps 1000 --learning-starts 500 --eval-interval 500 --quiet";
const std::string kShortA2c = "--algo a2c --env CartPole-v1 --steps 4000 --row-steps 1000 --eval-interval 500 --quiet";

}  // namespace

TEST_CASE("baseline results files: schema, one row per window, same seed same bytes, other seed differs") {
  for (const std::string& algo : {kShortDqn, kShortA2c}) {
    const bool dqn = algo == kShortDqn;
    CAPTURE(algo);
    REQUIRE(run(algo + " --seed 3 --out build/test_bl_a.csv") == 0);
    REQUIRE(run(algo + " --seed 3 --out build/test_bl_b.csv") == 0);
    REQUIRE(run(algo + " --seed 4 --out build/test_bl_c.csv") == 0);
    const auto rows = read_lines("build/test_bl_a.csv");
    REQUIRE(rows.size() == (dqn ? 4u : 5u));
    CHECK(rows[0] == micarl::RunLog::header(micarl::RunSchema::baseline));
    for (std::size_t r = 1; r < rows.size(); ++r) {
      const auto f = split_fields(rows[r]);
      REQUIRE(f.size() == 13);
      CHECK(f[0] == std::to_string(r));
      CHECK(f[1] == std::to_string(r * 1000));
      CHECK(f[3] != "nan");  // two evaluations per row
      CHECK(std::stod(f[3]) > 5);
      CHECK(f[5] == (dqn ? "nan" : f[5]));
      CHECK(f[6] == (dqn ? "nan" : f[6]));
      if (!dqn) CHECK(std::stod(f[5]) > 0);
      CHECK(f[7] == (dqn ? "128" : "256"));
      CHECK(f[9] != f[4]);  // the last update's loss, not the window mean
      CHECK(f[10] == (dqn ? "nan" : f[10]));
      CHECK(f[11] == (dqn ? "nan" : f[11]));
      if (!dqn) CHECK(f[10] != f[5]);
      CHECK(std::stod(f[12]) > 5);  // eval_end: the row's 100 paired episodes
    }
    CHECK(without_seconds("build/test_bl_a.csv") == without_seconds("build/test_bl_b.csv"));
    CHECK(without_seconds("build/test_bl_a.csv") != without_seconds("build/test_bl_c.csv"));
    // eval_end has its own streams: without it every other column is the same, eval_reward included.
    REQUIRE(run(algo + " --seed 3 --eval-end-episodes 0 --out build/test_bl_d.csv") == 0);
    const auto d = read_lines("build/test_bl_d.csv");
    REQUIRE(d.size() == rows.size());
    for (std::size_t r = 1; r < rows.size(); ++r) {
      auto fa = split_fields(rows[r]), fd = split_fields(d[r]);
      CHECK(fd[12] == "nan");
      fa[8] = fd[8] = "", fa[12] = fd[12] = "";
      CHECK(fa == fd);
    }
  }
  for (const char* f : {"build/test_bl_a.csv", "build/test_bl_b.csv", "build/test_bl_c.csv", "build/test_bl_d.csv"}) std::remove(f);
}

TEST_CASE("the _last columns: the means' value in a window of one update, and in one without") {
  // A2C: one update per 200-step row. DQN: one gradient step per 500-step row, none in the first.
  for (const std::string algo : {"--algo a2c --env CartPole-v1 --steps 1000 --row-steps 200",
                                  "--algo dqn --env CartPole-v1 --steps 2000 --row-steps 500 --learning-starts 500 "
                                  "--train-interval 500 --gradient-steps 1"}) {
    CAPTURE(algo);
    REQUIRE(run(algo + " --eval-interval 100 --eval-episodes 1 --quiet --seed 2 --out build/test_bl_last.csv") == 0);
    const auto rows = read_lines("build/test_bl_last.csv");
    REQUIRE(rows.size() == (algo.find("a2c") != std::string::npos ? 6u : 5u));
    for (std::size_t r = 1; r < rows.size(); ++r) {
      const auto f = split_fields(rows[r]);
      REQUIRE(f.size() == 13);
      CAPTURE(rows[r]);
      CHECK(f[9] == f[4]);
      CHECK(f[10] == f[5]);
      CHECK(f[11] == f[6]);
    }
    if (algo.find("dqn") != std::string::npos) CHECK(split_fields(rows[1])[9] == "0");  // no gradient step yet
  }
  std::remove("build/test_bl_last.csv");
}

TEST_CASE("baseline options come from an INI file too; the command line wins; unknown keys are errors") {
  { std::ofstream("build/test_bl.ini") << "algo = dqn\nenv = CartPole-v1\nsteps = 2000\nrow-steps = 1000\nlearning-starts = 100\nquiet = true\n"; }
  REQUIRE(run("--config build/test_bl.ini --out build/test_bl_ini.csv") == 0);
  CHECK(read_lines("build/test_bl_ini.csv").size() == 3u);
  REQUIRE(run("--config build/test_bl.ini --steps 1000 --out build/test_bl_ini.csv") == 0);
  CHECK(read_lines("build/test_bl_ini.csv").size() == 2u);
  { std::ofstream("build/test_bl_bad.ini") << "algo = a2c\nenv = CartPole-v1\nsteps = 2000\nepsilon-init = 0.5\n"; }
  CHECK(run("--config build/test_bl_bad.ini") == 2);  // a DQN key given to A2C
  for (const char* f : {"build/test_bl.ini", "build/test_bl_bad.ini", "build/test_bl_ini.csv"}) std::remove(f);
}

TEST_CASE("bad baseline options exit with status 2 before any work") {
  CHECK(run("--algo dqn --env CartPole-v1 --hidden 64,0") == 2);
  CHECK(run("--algo dqn --env CartPole-v1 --hidden 64,x") == 2);
  CHECK(run("--algo dqn --env CartPole-v1 --batch-size 0") == 2);
  CHECK(run("--algo dqn --env CartPole-v1 --buffer-size -5") == 2);
  CHECK(run("--algo dqn --env CartPole-v1 --steps 1500") == 2);  // not a multiple of --row-steps
  CHECK(run("--algo dqn --env CartPole-v1 --optimizer sgd") == 2);
  CHECK(run("--algo a2c --env CartPole-v1 --policy-hidden -64") == 2);
  CHECK(run("--algo a2c --env CartPole-v1 --value-hidden 0") == 2);
  CHECK(run("--algo a2c --env CartPole-v1 --batch-size 1") == 2);
  CHECK(run("--algo a2c --env CartPole-v1 --steps 0") == 2);
  CHECK(run("--algo a2c --env NoSuchEnv-v0") == 2);
  CHECK(run("--algo dqn --env NoSuchEnv-v0") == 2);
  CHECK(run("--algo dqn --env CartPole-v1 --no-such-option 1") == 2);
}

TEST_CASE("the baselines' --help lists the authors' defaults") {
  REQUIRE(std::system("build/micarl train --help > build/test_bl_help.txt 2>&1") == 0);
  std::ifstream in("build/test_bl_help.txt");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string help = ss.str();
  for (const char* expected : {"--buffer-size arg (=10000)", "--learning-starts arg (=5000)", "--batch-size arg (=200)",
                               "--epsilon-decay-steps arg (=20000)", "--tau arg (=0.005)",
                               "--entropy-coef arg (=0.01)", "--gamma arg (=0.99)", "--steps arg (=1000000)", "--lr arg (=0.0007)",
                               "--hidden arg (=64,64)", "--train-interval arg (=10)", "--gradient-steps arg (=10)"})
    CHECK_MESSAGE(help.find(expected) != std::string::npos, expected);
  std::remove("build/test_bl_help.txt");
}
