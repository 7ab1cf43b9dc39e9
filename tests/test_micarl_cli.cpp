// `micarl train --algo micarl` end to end: the results file, determinism, the INI file, errors.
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
#include "micarl/bf16.hpp"

namespace {

using namespace micarl::testing;

int micarl_train(const std::string& args, const std::string& out = "/dev/null") {
  return run_trainer(args, out, "build/test_micarl_cli.err");
}

const std::string kShort =
    "--algo micarl --env CartPole-v1 --n 3 --samples 400 --epochs 2 --iterations 3 --quiet";

}  // namespace

TEST_CASE("micarl results file: one row per iteration, same seed same bytes, other seed differs") {
  REQUIRE(micarl_train(kShort + " --envs 4 --eval-episodes 2 --seed 5 --out build/test_mc_a.csv") == 0);
  REQUIRE(micarl_train(kShort + " --envs 4 --eval-episodes 2 --seed 5 --out build/test_mc_b.csv") == 0);
  REQUIRE(micarl_train(kShort + " --envs 4 --eval-episodes 2 --seed 6 --out build/test_mc_c.csv") == 0);
  const auto rows = read_lines("build/test_mc_a.csv");
  REQUIRE(rows.size() == 4u);
  CHECK(rows[0] == micarl::RunLog::header());
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto f = split_fields(rows[r]);
    REQUIRE(f.size() == 10);
    CHECK(f[0] == std::to_string(r));
    CHECK(f[1] == std::to_string(r * 400));
    CHECK(std::stod(f[2]) > 5);   // training episodes completed
    CHECK(std::stod(f[3]) > 5);   // evaluation on fresh episodes
    CHECK(std::stod(f[4]) > 0);   // loss
    CHECK(std::stod(f[5]) > 0.5);  // entropy: near uniform this early
    CHECK(std::stod(f[5]) <= 1.0);
    CHECK(std::stod(f[6]) >= 0);  // KL
    CHECK(f[7] == std::to_string(3 * r));
    CHECK(std::stod(f[9]) > 5);   // eval_end: the row's 100 paired episodes
  }
  CHECK(without_seconds("build/test_mc_a.csv") == without_seconds("build/test_mc_b.csv"));
  CHECK(without_seconds("build/test_mc_a.csv") != without_seconds("build/test_mc_c.csv"));
  // Each evaluation has its own random streams: turning both off changes no training column, and
  // turning eval_end off changes no other column (eval_reward included).
  REQUIRE(micarl_train(kShort + " --envs 4 --seed 5 --eval-episodes 0 --eval-end-episodes 0 --out build/test_mc_d.csv") == 0);
  REQUIRE(micarl_train(kShort + " --envs 4 --seed 5 --eval-episodes 2 --eval-end-episodes 0 --out build/test_mc_f.csv") == 0);
  const auto a = read_lines("build/test_mc_a.csv"), d = read_lines("build/test_mc_d.csv"), g = read_lines("build/test_mc_f.csv");
  REQUIRE(d.size() == a.size());
  REQUIRE(g.size() == a.size());
  for (std::size_t r = 1; r < a.size(); ++r) {
    auto fa = split_fields(a[r]), fd = split_fields(d[r]), fg = split_fields(g[r]);
    CHECK(fd[3] == "nan");
    CHECK(fd[9] == "nan");
    CHECK(fg[9] == "nan");
    fa[8] = fd[8] = fg[8] = "", fa[9] = fd[9] = fg[9] = "";
    CHECK(fa == fg);
    fa[3] = fd[3] = "";
    CHECK(fa == fd);
  }
  // One environment copy: the paper's sampling.
  REQUIRE(micarl_train(kShort + " --envs 1 --out build/test_mc_e.csv") == 0);
  CHECK(read_lines("build/test_mc_e.csv").size() == 4u);
  for (const char* f : {"build/test_mc_a.csv", "build/test_mc_b.csv", "build/test_mc_c.csv", "build/test_mc_d.csv", "build/test_mc_e.csv",
                        "build/test_mc_f.csv"})
    std::remove(f);
}

TEST_CASE("micarl options come from an INI file with the same keys; the command line wins") {
  {
    std::ofstream("build/test_mc.ini") << "algo = micarl\nenv = CartPole-v1\nn = 2\nsamples = 300\nepochs = 1\n"
                                          "iterations = 4\nenvs = 3\neta = 0.5\nactivation = relu\nquiet = true\n";
  }
  REQUIRE(micarl_train("--config build/test_mc.ini --out build/test_mc_ini.csv") == 0);
  auto rows = read_lines("build/test_mc_ini.csv");
  REQUIRE(rows.size() == 5u);
  CHECK(split_fields(rows[4])[7] == "8");
  REQUIRE(micarl_train("--config build/test_mc.ini --iterations 2 --n 5 --out build/test_mc_ini.csv") == 0);
  rows = read_lines("build/test_mc_ini.csv");
  REQUIRE(rows.size() == 3u);
  CHECK(split_fields(rows[2])[7] == "10");
  std::remove("build/test_mc_ini.csv");
  std::remove("build/test_mc.ini");
}

TEST_CASE("micarl bad input: one line, exit 2, an existing results file left untouched") {
  const std::string out = "build/test_mc_kept.csv";
  { std::ofstream(out) << "a stored result\n"; }
  { std::ofstream("build/test_mc_bad.ini") << "algo = micarl\nenv = CartPole-v1\nbogus-key = 3\n"; }
  const std::string base = "--algo micarl --env CartPole-v1 --iterations 1 --samples 200 --quiet --out " + out;
  for (const std::string& bad :
       {std::string("--config build/test_mc_bad.ini --iterations 1 --out ") + out, base + " --eta 0", base + " --eta -1",
        base + " --n 0", base + " --n -3", base + " --samples 0", base + " --batch 0", base + " --epochs 0",
        base + " --envs 0", base + " --lr 0", base + " --gamma 1.5", base + " --activation sigmoid",
        base + " --no-such-option 1", std::string("--algo micarl --env NoSuchEnv-v0 --quiet --out ") + out,
        std::string("--algo nosuchalgo --env CartPole-v1 --quiet --out ") + out}) {
    CAPTURE(bad);
    CHECK(micarl_train(bad) == 2);
    CHECK(read_text(out) == "a stored result\n");
    const std::string err = read_text("build/test_micarl_cli.err");
    CHECK(!err.empty());
    CHECK(err.find('\n') == err.size() - 1);  // one line
  }
  std::remove(out.c_str());
  std::remove("build/test_mc_bad.ini");
}

TEST_CASE("a config file that is a directory or binary garbage is named as such, not 'missing --algo'") {
  { std::ofstream("build/test_mc_garbage.ini", std::ios::binary) << std::string("\x7f\x45\x4c\x46\x02\x01\x00\x13", 8); }
  CHECK(micarl_train("--config build/test_mc_garbage.ini") == 2);
  CHECK(read_text("build/test_micarl_cli.err") == "micarl: config file build/test_mc_garbage.ini is not a text INI file (byte \\x02 on line 1)\n");
  CHECK(micarl_train("--config build") == 2);
  CHECK(read_text("build/test_micarl_cli.err") == "micarl: config file build is a directory\n");
  { std::ofstream("build/test_mc_cr.ini") << "algo = micarl\r\nenv = CartPole-v1\r\nbogus = 1\r\n"; }
  CHECK(micarl_train("--config build/test_mc_cr.ini") == 2);
  CHECK(read_text("build/test_micarl_cli.err").find('\r') == std::string::npos);
  std::remove("build/test_mc_garbage.ini");
  std::remove("build/test_mc_cr.ini");
}

TEST_CASE("a diverging micarl run stops with a message and exit 3; a stored result stays") {
  const std::string out = "build/test_mc_diverged.csv";
  { std::ofstream(out) << "a stored result\n"; }
  CHECK(micarl_train("--algo micarl --env CartPole-v1 --n 3 --samples 500 --epochs 3 --iterations 5 --lr 1e30 --quiet --out " + out) == 3);
  CHECK(read_text(out) == "a stored result\n");
  CHECK(read_text("build/test_micarl_cli.err").find("not finite") != std::string::npos);
  CHECK_FALSE(std::ifstream(out + ".checkpoint").good());  // a diverged run is over: no checkpoint to resume
  std::remove(out.c_str());
}

TEST_CASE("micarl's progress lines name the setting, so that runs side by side can be told apart") {
  REQUIRE(micarl_train("--algo micarl --env CartPole-v1 --n 3 --eta 0.5 --samples 400 --epochs 2 --iterations 2 --seed 7") == 0);
  CHECK(read_text("build/test_micarl_cli.err").rfind("[micarl CartPole-v1 n3 eta0.5 E2 seed 7] 1/2 steps 400 ", 0) == 0);
}

TEST_CASE("--print-settings: the same lines for the paper's run and the grid's command of the same settings, others differ") {
  const std::string out = "build/test_mc_settings.out", err = "build/test_micarl_cli.err";
  const auto settings = [&](const std::string& args) {
    REQUIRE(run_trainer(args + " --print-settings", out, err) == 0);
    return read_text(out);
  };
  const std::string paper = settings("--config configs/micarl-Acrobot-v1-n50-eta1.ini --seed 1");
  const std::string grid = "--config configs/sweep.ini --env Acrobot-v1 --n 50 --eta 1";
  CHECK(paper.rfind("seed=1\n", 0) == 0);
  CHECK(paper.find("\nepochs=64\n") != std::string::npos);
  CHECK(paper.find("\nenvs=16\n") != std::string::npos);
  CHECK(settings(grid + " --epochs 64 --seed 1 --out build/test_mc_never.csv --quiet") == paper);  // --out, --quiet do not count
  CHECK(settings(grid + " --epochs 128 --seed 1") != paper);
  CHECK(settings(grid + " --epochs 64 --seed 1 --eval-episodes 5") != paper);
  CHECK(settings(grid + " --epochs 64 --seed 2") != paper);
  CHECK_FALSE(std::ifstream("build/test_mc_never.csv").good());  // nothing trained, nothing written
}

TEST_CASE("micarl train --help lists every option with its default") {
  REQUIRE(micarl_train("--help", "build/test_mc_help.txt") == 0);
  const std::string help = read_text("build/test_mc_help.txt");
  for (const char* option : {"--n arg (=10)", "--eta arg (=0.1)", "--epochs arg (=64)", "--iterations arg (=100)",
                             "--samples arg (=10000)", "--batch arg (=64)", "--lr arg (=0.001)", "--gamma arg (=0.99)",
                             "--activation arg (=tanh)", "--envs arg (=", "--eval-episodes arg (=10)", "--seed arg (=1)"}) {
    CAPTURE(option);
    CHECK(help.find(option) != std::string::npos);
  }
  std::remove("build/test_mc_help.txt");
}

TEST_CASE("--fan-in on the command line: all or a whole number, refused otherwise; with bf16 where the kernels are; recorded when given") {
  using micarl::testing::read_text;
  using micarl::testing::run_trainer;
  const std::string args = "--algo micarl --env CartPole-v1 --n 3 --samples 400 --epochs 2 --iterations 3 --envs 4 "
                           "--eval-episodes 1 --eval-end-episodes 2 --seed 3";
  for (const char* bad : {"-1", "x", "2.5", "", "3units"}) {
    CAPTURE(bad);
    CHECK(run_trainer(args + " --fan-in '" + bad + "' --out build/test_fan_bad.csv", "build/test_fan.out", "build/test_fan.err") == 2);
    CHECK(read_text("build/test_fan.err").find("--fan-in must be all or a whole number") != std::string::npos);
  }
  // With bf16 (where this binary has its kernels; elsewhere refused as any bf16 run).
  CHECK(run_trainer(args + " --fan-in 3 --precision bf16 --out build/test_fan_bf16.csv", "build/test_fan.out", "build/test_fan.err") ==
        (micarl::kBf16Kernels ? 0 : 2));
  if (!micarl::kBf16Kernels) CHECK(read_text("build/test_fan.err").find("needs the bf16 kernels") != std::string::npos);
  std::remove("build/test_fan_bf16.csv");
  CHECK(run_trainer(args + " --print-settings", "build/test_fan_default.txt", "build/test_fan.err") == 0);
  CHECK(read_text("build/test_fan_default.txt").find("fan-in") == std::string::npos);  // the paper's runs' records unchanged
  CHECK(run_trainer(args + " --fan-in 3 --print-settings", "build/test_fan_given.txt", "build/test_fan.err") == 0);
  CHECK(read_text("build/test_fan_given.txt").find("fan-in=3\n") != std::string::npos);
  // A fan-in of all the units a run will have is the default run, byte for byte (but its seconds).
  REQUIRE(run_trainer(args + " --out build/test_fan_all.csv", "build/test_fan.out", "build/test_fan.err") == 0);
  REQUIRE(run_trainer(args + " --fan-in 6 --out build/test_fan_6.csv", "build/test_fan.out", "build/test_fan.err") == 0);
  REQUIRE(run_trainer(args + " --fan-in 2 --out build/test_fan_2.csv", "build/test_fan.out", "build/test_fan.err") == 0);
  CHECK(micarl::testing::without_seconds("build/test_fan_all.csv") == micarl::testing::without_seconds("build/test_fan_6.csv"));
  CHECK(micarl::testing::without_seconds("build/test_fan_all.csv") != micarl::testing::without_seconds("build/test_fan_2.csv"));
  // A longer run (the checks L) begins as the shorter one of its seed, row for row: nothing that
  // shapes an iteration depends on how many iterations follow, so the 300-iteration runs' rows
  // 1-100 are the 100-iteration fan-in runs'.
  std::string five = args;
  five.replace(five.find("--iterations 3"), 14, "--iterations 5");
  REQUIRE(run_trainer(five + " --fan-in 2 --out build/test_fan_2_long.csv", "build/test_fan.out", "build/test_fan.err") == 0);
  const std::string shorter = micarl::testing::without_seconds("build/test_fan_2.csv"),
                    longer = micarl::testing::without_seconds("build/test_fan_2_long.csv");
  CHECK(longer.size() > shorter.size());
  CHECK(longer.compare(0, shorter.size(), shorter) == 0);
}
