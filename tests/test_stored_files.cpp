// Nothing stored is ever lost or faked: a full disk, a second writer, an output that
// is an input, a killed run. Each case runs build/micarl (built by `make test`) and checks that
// the stored file it would replace is byte-identical afterwards.
#include <doctest/doctest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli_helpers.hpp"
#include "io/run_log.hpp"

namespace fs = std::filesystem;
using namespace micarl::testing;

namespace {

const std::string kErr = "build/test_stored.err";
const std::string kStored = "a stored result\n";

// A directory of its own for each test, emptied first.
std::string fresh_directory(const std::string& name) {
  const std::string dir = "build/test_stored_" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Files of `dir` other than `keep` (temporaries, locks, checkpoints left behind).
std::string leftovers(const std::string& dir, const std::vector<std::string>& keep) {
  std::string out;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (std::find(keep.begin(), keep.end(), name) == keep.end()) out += name + " ";
  }
  return out;
}

// A results file of `rows` rows.
void write_run(const std::string& path, int rows, double reward) {
  std::ofstream f(path);
  f << micarl::RunLog::header(micarl::RunSchema::micarl, false) << "\n";
  for (int r = 1; r <= rows; ++r) f << r << "," << r * 100 << "," << reward + r << ",nan,0.5,0.9,0.01,3,0.125\n";
}

// Under a file-size limit of 1 KiB (what a full disk does to a writer: write(2) fails).
std::string limited(const std::string& command) { return "ulimit -f 1; exec " + command + " 2>" + kErr; }

const std::string kManyRows =
    "build/micarl train --algo micarl --env CartPole-v1 --n 1 --samples 64 --batch 32 --epochs 1 --envs 2 "
    "--iterations 30 --eval-episodes 0 --quiet";

}  // namespace

TEST_CASE("a full disk: train exits 2 naming the file and the reason, the stored result stays, no temporary") {
  const std::string dir = fresh_directory("full_train");
  const std::string out = dir + "/run.csv";
  { std::ofstream(out) << kStored; }
  CHECK(run_shell(limited(kManyRows + " --out " + out)) == 2);
  const std::string err = read_text(kErr);
  CHECK(err.find("cannot write " + out) != std::string::npos);
  CHECK(err.find("File too large") != std::string::npos);
  CHECK(read_text(out) == kStored);
  // The rows written before the disk filled up stay in the checkpoint: the same command resumes.
  CHECK(leftovers(dir, {"run.csv", "run.csv.checkpoint"}) == "");
  // Without the limit the same run completes.
  CHECK(run_shell(kManyRows + " --out " + out) == 0);
  CHECK(read_lines(out).size() == 31u);
  fs::remove_all(dir);
}

TEST_CASE("a really full disk (a 64 KiB tmpfs, when the tests run as root): exit 2, ENOSPC named, stored result kept") {
  if (geteuid() != 0) {
    MESSAGE("not root: the full-disk case is covered by the file-size limit above only");
    return;
  }
  const std::string dir = fresh_directory("tmpfs");
  if (run_shell("mount -t tmpfs -o size=64k micarl-test " + dir + " 2>/dev/null") != 0) {
    MESSAGE("tmpfs cannot be mounted here: the full-disk case is covered by the file-size limit above only");
    return;
  }
  struct Unmount {
    std::string dir;
    ~Unmount() { run_shell("umount " + dir); }
  } unmount{dir};
  const std::string out = dir + "/run.csv";
  { std::ofstream(out) << kStored; }
  run_shell("dd if=/dev/zero of=" + dir + "/fill bs=4k 2>/dev/null");  // until the disk is full
  CHECK(run_shell(kManyRows + " --out " + out + " 2>" + kErr) == 2);
  const std::string err = read_text(kErr);
  CHECK(err.find("cannot write ") != std::string::npos);
  CHECK(err.find("No space left on device") != std::string::npos);
  CHECK(read_text(out) == kStored);
  CHECK(leftovers(dir, {"run.csv", "fill", "run.csv.checkpoint"}) == "");
}

TEST_CASE("a full disk: summarize and claims exit 2 and keep the stored mean and report") {
  const std::string dir = fresh_directory("full_other");
  write_run(dir + "/a.csv", 40, 1);
  write_run(dir + "/b.csv", 40, 2);
  { std::ofstream(dir + "/mean.csv") << kStored; }
  CHECK(run_shell(limited("build/micarl summarize --out " + dir + "/mean.csv " + dir + "/a.csv " + dir + "/b.csv")) == 2);
  CHECK(read_text(kErr).find("cannot write " + dir + "/mean.csv") != std::string::npos);
  CHECK(read_text(dir + "/mean.csv") == kStored);

  for (const char* config : {"dqn-CartPole-v1", "micarl-CartPole-v1-n10-eta0.1", "micarl-Acrobot-v1-n50-eta1",
                             "micarl-Pendulum-v1-n50-eta0.1", "micarl-MountainCar-v0-n50-eta0.1"}) {
    fs::create_directories(dir + "/results/runs/" + config);
    write_run(dir + "/results/runs/" + config + "/seed1.csv", 40, 1);
  }
  { std::ofstream(dir + "/claims.md") << kStored; }
  CHECK(run_shell(limited("build/micarl claims --results " + dir + "/results --out " + dir +
                          "/claims.md --best CartPole-v1=n10-eta0.1 Acrobot-v1=n50-eta1 Pendulum-v1=n50-eta0.1 "
                          "MountainCar-v0=n50-eta0.1")) == 2);
  CHECK(read_text(kErr).find("cannot write " + dir + "/claims.md") != std::string::npos);
  CHECK(read_text(dir + "/claims.md") == kStored);
  CHECK(leftovers(dir, {"a.csv", "b.csv", "mean.csv", "claims.md", "results"}) == "");
  fs::remove_all(dir);
}

namespace {

// A run that goes on until it is killed (the network grows by one unit per iteration).
const std::string kEndless =
    "build/micarl train --algo micarl --env CartPole-v1 --n 1 --samples 64 --batch 32 --epochs 1 --envs 2 "
    "--iterations 10000 --eval-episodes 0 --quiet";

// Polls `ready` every 20 ms for up to `seconds`.
template <class Ready>
bool wait_for(Ready&& ready, double seconds) {
  for (int k = 0; k < seconds * 50; ++k) {
    if (ready()) return true;
    usleep(20000);
  }
  return ready();
}

long read_pid(const std::string& path) { return std::stol("0" + read_text(path)); }

}  // namespace

TEST_CASE("a second writer of the same result exits 2 at once; the first one's lock dies with it") {
  const std::string dir = fresh_directory("writers");
  const std::string out = dir + "/run.csv";
  { std::ofstream(out) << kStored; }
  REQUIRE(run_shell(kEndless + " --out " + out + " >/dev/null 2>&1 & echo -n $! >" + dir + "/pid") == 0);
  const long first = read_pid(dir + "/pid");
  REQUIRE(first > 0);
  const std::string temporary = out + ".partial." + std::to_string(first);
  REQUIRE(wait_for([&] { return fs::exists(temporary) && fs::exists(out + ".lock") && fs::exists(out + ".checkpoint"); }, 5));

  const auto start = std::chrono::steady_clock::now();
  CHECK(run_shell(kManyRows + " --out " + out + " 2>" + kErr) == 2);
  CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < 3);
  CHECK(read_text(kErr).find("another run is writing " + out) != std::string::npos);
  CHECK(read_text(out) == kStored);
  CHECK(fs::exists(temporary));  // the first writer's temporary is not touched by the second

  // Killed: its lock goes with it, and the next writer removes the temporary it left.
  kill(static_cast<pid_t>(first), SIGKILL);
  REQUIRE(wait_for([&] { return !process_alive(first); }, 5));
  CHECK(read_text(out) == kStored);
  // Its checkpoint belongs to its own command: another one is refused until it is removed.
  CHECK(run_shell(kManyRows + " --out " + out + " 2>" + kErr) == 2);
  CHECK(read_text(kErr).find("belongs to another command") != std::string::npos);
  fs::remove(out + ".checkpoint");
  CHECK(run_shell(kManyRows + " --out " + out + " 2>" + kErr) == 0);
  CHECK(read_lines(out).size() == 31u);
  // Beside the result, its provenance: which source, build and command made it.
  const std::string provenance = read_text(dir + "/run.provenance");
  for (const std::string key : {"source_commit = ", "source_sha256 = ", "compiler = ", "cxxflags = ", "isa = x86-64",
                                "cpu = ", "finished = 20", "wall_seconds = ", "resumed_from_checkpoint = no"})
    CHECK_MESSAGE(provenance.find("\n" + key) != std::string::npos, key);
  CHECK(provenance.find("\ncommand = build/micarl train ") != std::string::npos);
  CHECK(provenance.find(" --out " + out + "\n") != std::string::npos);
  CHECK(leftovers(dir, {"run.csv", "run.provenance", "pid"}) == "");
  fs::remove_all(dir);
}

TEST_CASE("--stop-with-parent: a trainer whose parent is killed stops instead of writing on") {
  const std::string dir = fresh_directory("orphan");
  const std::string out = dir + "/run.csv";
  // The trainer's parent is the shell, which becomes `sleep 1`: when that ends, so does the run.
  REQUIRE(run_shell(kEndless + " --stop-with-parent --out " + out + " >/dev/null 2>&1 & echo -n $! >" + dir +
                    "/pid; exec sleep 1") == 0);
  const long trainer = read_pid(dir + "/pid");
  REQUIRE(trainer > 0);
  CHECK(wait_for([&] { return !process_alive(trainer); }, 5));
  if (process_alive(trainer)) kill(static_cast<pid_t>(trainer), SIGKILL);
  CHECK_FALSE(fs::exists(out));
  fs::remove_all(dir);
}
