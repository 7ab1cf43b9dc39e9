// Inputs checked before any work : each bad input exits 2 with one
// line naming the problem, at once, and leaves the stored file (or the input) byte-identical.
#include <doctest/doctest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli_helpers.hpp"
#include "common/input_checks.hpp"
#include "micarl/micarl.hpp"
#include "micarl/micarl_limits.hpp"

namespace fs = std::filesystem;
using namespace micarl::testing;

namespace {

const std::string kErr = "build/test_input_checks.err";
const std::string kStored = "a stored result\n";
const std::string kRun = "--algo micarl --env CartPole-v1 --n 2 --samples 100 --epochs 1 --iterations 2 --quiet";

// Exit status of `micarl ARGS` (stderr to kErr) and how long it took.
int command(const std::string& args, double* seconds = nullptr) {
  const auto start = std::chrono::steady_clock::now();
  const int status = run_shell("build/micarl " + args + " >/dev/null 2>" + kErr);
  if (seconds) *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return status;
}

bool err_has(const std::string& text) { return read_text(kErr).find(text) != std::string::npos; }

}  // namespace

TEST_CASE("bad seeds and reals are refused, not wrapped or run: --seed -1, --eta 1e300, --lr inf") {
  const std::string out = "build/test_input_checks_kept.csv";
  { std::ofstream(out) << kStored; }
  for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
           {"--seed -1", "--seed must be an integer from 0"},
           {"--seed 1.5", "--seed must be an integer"},
           {"--seed 18446744073709551616", "--seed must be an integer"},
           {"--seed=+3", "--seed must be an integer"},
           {"--eta 1e300", "--eta must be a finite number that a float can hold"},
           {"--eta inf", "--eta must be a finite number"},
           {"--eta nan", "--eta must be a finite number"},
           {"--eta 1e30", "--eta 1e+30 is too large for float: eta * iterations * max|r| / (1 - gamma)"},
           {"--lr inf", "--lr must be a finite number"},
           {"--lr 1e-50", "--lr must be a finite number"},
           {"--gamma 1e-60", "--gamma must be a finite number"}}) {
    CAPTURE(args);
    double seconds = 0;
    CHECK(command("train " + kRun + " " + args + " --out " + out, &seconds) == 2);
    CHECK(err_has(message));
    CHECK(seconds < 2);
    CHECK(read_text(out) == kStored);
  }
  // The baselines' reals too: exit 2 (bad input), not 3 (divergence).
  CHECK(command("train --algo dqn --env CartPole-v1 --steps 1000 --row-steps 1000 --lr inf --out " + out) == 2);
  CHECK(command("train --algo a2c --env CartPole-v1 --steps 1000 --row-steps 1000 --entropy-coef 1e39 --out " + out) == 2);
  CHECK(read_text(out) == kStored);
  // The largest seed is a seed.
  CHECK(command("train " + kRun + " --eval-episodes 0 --seed 18446744073709551615") == 0);
  std::remove(out.c_str());
}

TEST_CASE("the eta bound: eta * iterations * max|r| * 1/(1-gamma) must stay below 1e30") {
  micarl::MicaRLSettings s;
  s.eta = 5, s.iterations = 100, s.gamma = 0.99;  // the paper's largest eta
  CHECK(micarl::micarl_logit_bound(s, 16.27) == doctest::Approx(5 * 100 * 16.27 * 100));
  s.gamma = 1;  // no discount: the horizon is the run's steps
  CHECK(micarl::micarl_logit_bound(s, 1) == doctest::Approx(5.0 * 100 * 100 * 10000));
  s.eta = 1e30, s.gamma = 0.99;
  CHECK_THROWS_AS(micarl::check_micarl_limits(s, "CartPole-v1"), micarl::ConfigError);
}

TEST_CASE("--n 1000000: exit 2 at once with the memory it would need, no crash") {
  double seconds = 0;
  CHECK(command("train --algo micarl --env CartPole-v1 --n 1000000 --quiet --out build/test_input_big.csv", &seconds) == 2);
  CHECK(seconds < 2);
  CHECK(err_has("this run needs about "));
  CHECK(err_has("GB this machine has (MemTotal in /proc/meminfo)"));
  CHECK_FALSE(fs::exists("build/test_input_big.csv"));
  // The estimate: the feature store dominates; n = 50 (the paper's largest) needs about 0.3 GB.
  micarl::MicaRLSettings s;
  s.block_size = 50;
  const double bytes = micarl::micarl_memory_bytes(s, 4, 2);
  CHECK(bytes > 4.0 * 5008 * 11266);
  CHECK(bytes < 0.5e9);
  // --precision bf16 adds the store's bf16 copy: half the float store again.
  s.bf16 = true;
  const double with_copy = micarl::micarl_memory_bytes(s, 4, 2);
  CHECK(with_copy - bytes > 2.0 * 5024 * 11266);
  CHECK(with_copy - bytes < 2.0 * 5024 * 11400);
}

TEST_CASE("a run the system cannot give memory to: a clear message and exit 2, no crash, nothing stored") {
  // Within MemTotal, so past the estimate, but not within a 500 MB address-space limit.
  CHECK(run_shell("ulimit -v 500000; exec build/micarl train --algo micarl --env CartPole-v1 --n 200 --quiet "
                  "--out build/test_input_oom.csv 2>" + kErr) == 2);
  CHECK(read_text(kErr) == "micarl: out of memory: the run needs more memory than the system could give\n");
  CHECK_FALSE(fs::exists("build/test_input_oom.csv"));
  CHECK_FALSE(fs::exists("build/test_input_oom.csv.lock"));
}

TEST_CASE("--out that is a directory, an input, or in a missing directory: exit 2 before any work") {
  const std::string dir = "build/test_input_out";
  fs::remove_all(dir);
  fs::create_directories(dir + "/sub");
  { std::ofstream(dir + "/c.ini") << "algo = micarl\nenv = CartPole-v1\nn = 2\nsamples = 100\nepochs = 1\niterations = 2\n"; }
  const std::string ini = read_text(dir + "/c.ini");
  double seconds = 0;
  CHECK(command("train --algo micarl --env CartPole-v1 --quiet --out " + dir + "/sub", &seconds) == 2);
  CHECK(err_has("--out " + dir + "/sub is a directory"));
  CHECK(seconds < 2);
  CHECK_FALSE(fs::exists(dir + "/sub.partial"));
  CHECK(command("train --config " + dir + "/c.ini --out " + dir + "/c.ini") == 2);
  CHECK(err_has("is the input " + dir + "/c.ini"));
  CHECK(command("train --config " + dir + "/c.ini --out ./" + dir + "/sub/../c.ini") == 2);  // same file
  CHECK(read_text(dir + "/c.ini") == ini);
  CHECK(command("train " + kRun + " --out " + dir + "/missing/run.csv") == 2);
  CHECK(err_has("the directory " + dir + "/missing does not exist"));

  // summarize --out a.csv a.csv b.csv used to replace run a with the mean.
  const std::string header = "iteration,steps,reward,eval_reward,loss,entropy,kl,hidden,seconds\n";
  { std::ofstream(dir + "/a.csv") << header << "1,100,1,nan,0.5,0.9,0.01,3,0.1\n"; }
  { std::ofstream(dir + "/b.csv") << header << "1,100,3,nan,0.5,0.9,0.01,3,0.1\n"; }
  const std::string a = read_text(dir + "/a.csv");
  CHECK(command("summarize --out " + dir + "/a.csv " + dir + "/a.csv " + dir + "/b.csv") == 2);
  CHECK(err_has("is the input " + dir + "/a.csv"));
  CHECK(read_text(dir + "/a.csv") == a);
  CHECK(command("summarize --out " + dir + " " + dir + "/a.csv " + dir + "/b.csv") == 2);
  CHECK(command("summarize --out " + dir + "/mean.csv " + dir + "/a.csv " + dir + "/b.csv") == 0);

  // A device or a pipe is refused: the rename at the end would replace it (as root, /dev/null).
  CHECK(command("summarize --out /dev/null " + dir + "/a.csv " + dir + "/b.csv") == 2);
  CHECK(err_has("--out /dev/null is not a regular file"));
  CHECK(command("claims --results results --best CartPole-v1=n10-eta0.1 --out /dev/null") == 2);
  CHECK(fs::is_character_file("/dev/null"));
  fs::remove_all(dir);
}

TEST_CASE("printable escapes the bytes that would break a one-line message") {
  CHECK(micarl::printable("ok,1.5") == "ok,1.5");
  CHECK(micarl::printable("x\r") == "x\\x0D");
  CHECK(micarl::printable(std::string("\0\xff", 2)) == "\\x00\\xFF");
  CHECK(micarl::printable(micarl::printable("a\tb")) == "a\\x09b");  // idempotent
  // Every message of the trainer: an unknown environment named with a carriage return.
  CHECK(command("train --algo micarl --env $(printf \"Cart\\r\") --quiet") == 2);
  CHECK(read_text(kErr).find('\r') == std::string::npos);
  CHECK(err_has("unknown environment 'Cart\\x0D'"));
}
