// A killed run loses at most one row: kill -9 at random rows, resume with the same
// command, and the results file has exactly the bytes of an uninterrupted run (seconds aside).
// A checkpoint of another command or binary, or a damaged one, is refused with exit 2. The
// baselines' window (its sums and last update) survives a checkpoint taken inside it.
#include <doctest/doctest.h>
#include <signal.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "baselines/a2c.hpp"
#include "io/checkpoint.hpp"
#include "cli_helpers.hpp"
#include "baselines/dqn.hpp"

namespace fs = std::filesystem;
using namespace micarl::testing;

namespace {

// Starts `build/micarl train ARGS --out OUT` in the background (stderr appended to ERR); its pid.
long start(const std::string& args, const std::string& out, const std::string& err, const std::string& dir) {
  REQUIRE(run_shell("build/micarl train " + args + " --out " + out + " 2>>" + err + " & echo -n $! >" + dir + "/pid") == 0);
  return std::stol("0" + read_text(dir + "/pid"));
}

// Kills the run with SIGKILL once its temporary holds `rows` rows (or once it has ended).
void kill_at_row(long pid, const std::string& out, std::size_t rows, int extra_microseconds) {
  const std::string temporary = out + ".partial." + std::to_string(pid);
  for (int k = 0; k < 20000 && process_alive(pid); ++k) {
    if (read_lines(temporary).size() >= rows + 1) break;
    usleep(500);
  }
  usleep(extra_microseconds);
  kill(static_cast<pid_t>(pid), SIGKILL);
  for (int k = 0; k < 1000 && process_alive(pid); ++k) usleep(1000);
}

// Runs ARGS uninterrupted, then again killed `kills` times at random rows and resumed; compares.
void check_resume(const std::string& name, const std::string& args, int rows, int kills) {
  const std::string dir = "build/test_checkpoint_" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string reference = dir + "/reference.csv", out = dir + "/run.csv", err = dir + "/err";
  REQUIRE(run_shell("build/micarl train " + args + " --quiet --out " + reference) == 0);
  std::mt19937 random(std::hash<std::string>()(name));
  for (int k = 0; k < kills; ++k) {
    const long pid = start(args, out, err, dir);
    REQUIRE(pid > 0);
    kill_at_row(pid, out, 1 + random() % (rows - 2), random() % 5000);  // before the last row
  }
  CHECK_FALSE(fs::exists(out));  // killed: nothing under the final name
  CHECK(read_text(err).find("resumed from its checkpoint after row") != std::string::npos);
  REQUIRE(run_shell("build/micarl train " + args + " --out " + out + " 2>>" + err) == 0);
  CHECK(read_lines(out).size() == static_cast<std::size_t>(rows) + 1);
  CHECK(without_seconds(out) == without_seconds(reference));
  CHECK_FALSE(fs::exists(out + ".checkpoint"));  // removed on completion, with every temporary
  CHECK_FALSE(fs::exists(out + ".lock"));
  for (const auto& entry : fs::directory_iterator(dir))
    CHECK(entry.path().filename().string().find(".partial.") == std::string::npos);
  fs::remove_all(dir);
}

}  // namespace

TEST_CASE("micarl: killed at random iterations and resumed, the same bytes as an uninterrupted run") {
  check_resume("micarl",
               "--algo micarl --env CartPole-v1 --n 4 --samples 20000 --epochs 16 --iterations 10 --envs 4 "
               "--eval-episodes 2 --seed 4",
               10, 4);
}

TEST_CASE("micarl with a fan-in (blocks reading two ranges of the features): killed and resumed, the same bytes") {
  check_resume("micarlfan",
               "--algo micarl --env CartPole-v1 --n 4 --fan-in 6 --samples 20000 --epochs 16 --iterations 10 --envs 4 "
               "--eval-episodes 2 --seed 4",
               10, 4);
}

TEST_CASE("micarl with one environment copy on Pendulum (cached trigonometry, episodes across rows)") {
  check_resume("micarl1",
               "--algo micarl --env Pendulum-v1 --n 3 --samples 15000 --epochs 12 --iterations 8 --envs 1 "
               "--eval-episodes 1 --seed 2",
               8, 3);
}

TEST_CASE("dqn and a2c: killed at random rows and resumed, the same bytes") {
  check_resume("dqn",
               "--algo dqn --env CartPole-v1 --steps 6000 --row-steps 500 --learning-starts 500 --eval-interval 250 "
               "--eval-episodes 2 --seed 3",
               12, 3);
  // 550-step rows and 200-step updates: the batch being filled straddles the checkpoints.
  check_resume("a2c",
               "--algo a2c --env Acrobot-v1 --steps 8800 --row-steps 550 --eval-interval 550 --eval-episodes 1 "
               "--optimizer adam --seed 3",
               16, 3);
}

namespace {

// x and y are the same double (NaN included).
bool same(double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; }

// The window's sums and last update are in a baseline's checkpoint: `agent` is saved mid-window,
// just after an update, restored into an agent of another seed, and both write the same row then
// and one window later. (The trainer checkpoints at row boundaries, where the window is empty, so
// the kill tests above cannot tell a field missing here.)
template <class Agent, class Settings>
void check_window_restored(const Settings& settings, int steps, int window) {
  Agent agent("CartPole-v1", settings, 7), restored("CartPole-v1", settings, 8);
  for (int t = 0; t < steps; ++t) agent.step();
  micarl::CheckpointWriter out;
  agent.save(out);
  micarl::CheckpointReader in("in memory", out.bytes(), 0);
  restored.load(in);
  for (int k = 0; k < 2; ++k) {
    const micarl::RunRow a = agent.take_window(), b = restored.take_window();
    CAPTURE(k);
    CHECK(a.loss_last != 0);  // the window has updates: a last-update field left out would read 0
    using Pair = std::pair<double, double>;
    for (const auto& [x, y] : {Pair{a.loss, b.loss}, Pair{a.entropy, b.entropy}, Pair{a.kl, b.kl}, Pair{a.loss_last, b.loss_last},
                               Pair{a.entropy_last, b.entropy_last}, Pair{a.kl_last, b.kl_last}})
      CHECK(same(x, y));
    for (int t = 0; t < window; ++t) agent.step(), restored.step();
  }
}

}  // namespace

TEST_CASE("dqn and a2c checkpoints hold the window's sums and its last update") {
  micarl::DqnSettings dqn;
  dqn.learning_starts = 100;
  check_window_restored<micarl::Dqn>(dqn, 150, 50);  // saved after the gradient steps of step 150
  micarl::A2cSettings a2c;
  a2c.batch_size = 20;
  check_window_restored<micarl::A2c>(a2c, 60, 60);  // saved just after the third update
}

TEST_CASE("a checkpoint of another command, another binary or a damaged one is refused with exit 2") {
  const std::string dir = "build/test_checkpoint_refused";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string out = dir + "/run.csv", err = dir + "/err", cp = out + ".checkpoint";
  const std::string args =
      "--algo micarl --env CartPole-v1 --n 4 --samples 20000 --iterations 10 --envs 4 --eval-episodes 0";
  const long pid = start(args + " --seed 4 --epochs 16", out, err, dir);
  kill_at_row(pid, out, 2, 0);
  REQUIRE(fs::exists(cp));
  const std::string saved = read_text(cp);
  const auto refused = [&](const std::string& command, const std::string& message) {
    CAPTURE(command);
    CHECK(run_shell("build/micarl train " + command + " --out " + out + " 2>" + err) == 2);
    CHECK(read_text(err).find(message) != std::string::npos);
    CHECK_FALSE(fs::exists(out));
  };
  refused(args + " --seed 5 --epochs 16", "belongs to another command (the checkpoint's seed=4, this run's seed=5)");
  refused(args + " --seed 4 --epochs 15", "the checkpoint's epochs=16, this run's epochs=15");
  CHECK(read_text(cp) == saved);  // refused, not used and not replaced

  // Another binary: the tag is the hash of the binary's bytes.
  // (After the magic line, the payload's length and checksum, the tag's length; the checksum is
  // recomputed: the test stands for a valid checkpoint of another binary, not a damaged one.)
  std::string payload = saved.substr(saved.find('\n') + 1 + 8 + 32);
  payload.replace(8, 16, "0123456789abcdef");
  const std::string other = micarl::RunCheckpoint::file_bytes(payload);
  { std::ofstream(cp, std::ios::binary) << other; }
  refused(args + " --seed 4 --epochs 16", "was written by another build of micarl (binary 0123456789abcdef");
  // --restart-stale-checkpoint (make's runs): the run starts over instead, and completes.
  CHECK(run_shell("build/micarl train " + args + " --seed 4 --epochs 16 --restart-stale-checkpoint --out " + out + " 2>" +
                  err) == 0);
  CHECK(read_text(err).find("was written by another build of micarl: starting the run over") != std::string::npos);
  CHECK(read_text(err).find("resumed from its checkpoint") == std::string::npos);
  CHECK(fs::exists(out));
  CHECK_FALSE(fs::exists(cp));
  fs::remove(out);
  fs::remove(dir + "/run.provenance");
  // ... but not a checkpoint of another command: that is a mistake, not a new version.
  { std::ofstream(cp, std::ios::binary) << saved; }
  refused(args + " --seed 5 --epochs 16 --restart-stale-checkpoint", "belongs to another command (the checkpoint's seed=4");
  { std::ofstream(cp, std::ios::binary) << saved.substr(0, saved.size() - 100); }
  refused(args + " --seed 4 --epochs 16", "is damaged (cut short)");
  { std::ofstream(cp, std::ios::binary) << saved; }
  CHECK(run_shell("build/micarl train " + args + " --seed 4 --epochs 16 --out " + out + " 2>" + err) == 0);
  CHECK(read_text(err).find("resumed from its checkpoint after row") != std::string::npos);
  CHECK_FALSE(fs::exists(cp));
  fs::remove_all(dir);
}
