// The stored results still come from this code: `make check-results`' cheapest comparison (the
// first rows of one stored MicaRL run and one stored A2C run), so that a change which silently
// invalidates the stored results fails the suite; and the check itself, on a tampered copy.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_helpers.hpp"

using namespace micarl::testing;
namespace fs = std::filesystem;

TEST_CASE("the first rows of stored MicaRL and A2C runs come back byte for byte (seconds aside)") {
  const std::string out = "build/test_stored_results.out";
  const int status = run_shell("tests/check_results.sh build/micarl results/runs/micarl-CartPole-v1-n10-eta0.1/seed1.csv:3 "
                               "results/runs/a2c-CartPole-v1/seed1.csv:3 >" + out + " 2>&1");
  const std::string text = read_text(out);
  MESSAGE(text);
  CHECK(status == 0);
  // Either the same, or skipped because the stored run names another instruction set.
  for (const std::string run : {"micarl-CartPole-v1-n10-eta0.1", "a2c-CartPole-v1"})
    CHECK((text.find("results/runs/" + run + "/seed1.csv: same (its first 3 rows)") != std::string::npos ||
           text.find("results/runs/" + run + "/seed1.csv: skipped") != std::string::npos));
}

// A2C CartPole seed 1 as the run rule makes it (configs/a2c-CartPole-v1.ini), made by this binary
// (its first `rows` rows only, when given): a stored run that this machine can reproduce, whatever
// instruction set the package's own stored runs were made for. Its provenance goes beside it.
void make_a2c_run(const std::string& path, int rows = 0) {
  const std::string limit = rows ? " --steps " + std::to_string(rows * 10000) : "";
  REQUIRE(run_shell("build/micarl train --config configs/a2c-CartPole-v1.ini --seed 1 --quiet" + limit + " --out " + path +
                    " 2>/dev/null") == 0);
}

TEST_CASE("check-results names the first row that differs, exits 1, and skips another instruction set") {
  const std::string dir = "build/test_check_results/runs/a2c-CartPole-v1";
  fs::remove_all("build/test_check_results");
  fs::create_directories(dir);
  make_a2c_run("build/test_check_results/source.csv", 3);
  // Row 2 of a copy of such a run, one digit changed.
  std::ifstream in("build/test_check_results/source.csv");
  std::ofstream copy(dir + "/seed1.csv");
  std::string line;
  for (int k = 0; std::getline(in, line); ++k) {
    if (k == 2) line[line.find(',') + 1] = line[line.find(',') + 1] == '9' ? '8' : '9';  // the steps column
    copy << line << "\n";
  }
  copy.close();
  CHECK(run_shell("tests/check_results.sh build/micarl " + dir + "/seed1.csv:3 >build/test_check_results/out 2>&1") != 0);
  CHECK(read_text("build/test_check_results/out").find(dir + "/seed1.csv: differs from row 2") != std::string::npos);
  CHECK(read_text("build/test_check_results/out").find("check-results: 0 same, 1 differ, 0 skipped") != std::string::npos);
  // Stored by a binary for another instruction set: equal bytes are not expected, so it is skipped.
  { std::ofstream(dir + "/seed1.provenance") << "compiler = g++ 12.2.0\nmarch = armv8-a\nisa = armv8-a+neon\n"; }
  CHECK(run_shell("tests/check_results.sh build/micarl " + dir + "/seed1.csv:3 >build/test_check_results/out 2>&1") == 0);
  CHECK(read_text("build/test_check_results/out").find("skipped (stored by a binary for armv8-a (g++ 12.2.0)") != std::string::npos);
  // The same -march name is not the same instruction set: GCC 12 calls both a Zen 3 and a Zen 5
  // "znver3", and only the second has AVX-512. The isa line decides.
  std::string provenance = read_text("build/test_check_results/source.provenance");
  const std::size_t isa = provenance.find("\nisa = ") + 7;
  const std::string own = provenance.substr(isa, provenance.find('\n', isa) - isa);
  const std::string other = own.find("+avx512f") != std::string::npos ? own.substr(0, own.find("+avx512f")) : own + "+avx512f";
  { std::ofstream(dir + "/seed1.provenance") << std::string(provenance).replace(isa, own.size(), other); }
  CHECK(run_shell("tests/check_results.sh build/micarl " + dir + "/seed1.csv:3 >build/test_check_results/out 2>&1") == 0);
  CHECK(read_text("build/test_check_results/out").find(dir + "/seed1.csv: skipped") != std::string::npos);
  // An extension that does not change the arithmetic (here sha), and the older, shorter isa lines
  // that listed only the vector extensions, are the same target.
  const std::string shorter = own.find("+sha") != std::string::npos ? std::string(own).erase(own.find("+sha"), 4) : own + "+sha";
  { std::ofstream(dir + "/seed1.provenance") << std::string(provenance).replace(isa, own.size(), shorter); }
  CHECK(run_shell("tests/check_results.sh build/micarl " + dir + "/seed1.csv:3 >build/test_check_results/out 2>&1") != 0);
  CHECK(read_text("build/test_check_results/out").find(dir + "/seed1.csv: differs from row 2") != std::string::npos);
  // Nor is the order they are listed in: older files have avx2+fma, newer ones fma+avx2.
  std::string reordered = own;
  const std::size_t fma = reordered.find("+fma"), avx2 = reordered.find("+avx2");
  if (fma != std::string::npos && avx2 != std::string::npos) {
    reordered.erase(avx2, 5);
    reordered.insert(reordered.find("+fma"), "+avx2");  // now ...+avx2+fma...
    CHECK(reordered != own);
    { std::ofstream(dir + "/seed1.provenance") << std::string(provenance).replace(isa, own.size(), reordered); }
    CHECK(run_shell("tests/check_results.sh build/micarl " + dir + "/seed1.csv:3 >build/test_check_results/out 2>&1") != 0);
    CHECK(read_text("build/test_check_results/out").find(dir + "/seed1.csv: differs from row 2") != std::string::npos);
  }
  fs::remove_all("build/test_check_results");
}

// A whole A2C CartPole run of 5 rows (tests/data/short-configs, where check_results.sh finds its
// configuration too): the provenance and remake checks run it again and again.
const std::string kShortConfigs = "tests/data/short-configs";
void make_short_a2c_run(const std::string& path) {
  REQUIRE(run_shell("build/micarl train --config " + kShortConfigs + "/a2c-CartPole-v1.ini --seed 1 --quiet --out " + path +
                    " 2>/dev/null") == 0);
}

TEST_CASE("check-results' sample, on an instruction set that made none of it, runs the quickest stored run of each kind it made") {
  const std::string root = "build/test_check_sample", a2c = root + "/runs/a2c-CartPole-v1", dqn = root + "/runs/dqn-CartPole-v1";
  const std::string sample = "CONFIG_DIR=tests/data/short-configs RESULTS_DIR=" + root + " tests/check_results.sh build/micarl > " +
                             root + "/out 2>&1";
  fs::remove_all(root);
  fs::create_directories(a2c);
  fs::create_directories(dqn);
  // The sample's one run here (every A2C run is in it) was made for another instruction set.
  { std::ofstream(a2c + "/seed1.csv") << "iteration,steps\n1,10000\n"; }
  { std::ofstream(a2c + "/seed1.provenance") << "compiler = g++ 12.2.0\nmarch = armv8-a\nisa = armv8-a+neon\n"; }
  // Two DQN runs of this binary's instruction set outside the sample (it takes DQN seed 1 only):
  // seed 2, quick, really made; seed 3, a copy of seed 2's files that claims a longer wall time:
  // run again, it would differ (another seed), so it must not be the one chosen.
  const std::string train = "build/micarl train --config tests/data/short-configs/dqn-CartPole-v1.ini --seed 2";
  REQUIRE(run_shell(train + " --quiet --out " + dqn + "/seed2.csv 2>/dev/null") == 0);
  REQUIRE(run_shell(train + " --print-settings > " + dqn + "/seed2.settings") == 0);
  fs::copy_file(dqn + "/seed2.csv", dqn + "/seed3.csv");
  fs::copy_file(dqn + "/seed2.settings", dqn + "/seed3.settings");
  std::string provenance = read_text(dqn + "/seed2.provenance");
  const std::size_t wall = provenance.find("\nwall_seconds = ") + 16;
  { std::ofstream(dqn + "/seed3.provenance") << provenance.replace(wall, provenance.find('\n', wall) - wall, "9999"); }
  CHECK(run_shell(sample) == 0);
  std::string out = read_text(root + "/out");
  MESSAGE(out);
  CHECK(out.find(a2c + "/seed1.csv: skipped") != std::string::npos);
  CHECK(out.find(dqn + "/seed2.csv: same\n") != std::string::npos);
  CHECK(out.find("seed3") == std::string::npos);
  CHECK(out.find("check-results: 1 same, 0 differ, 1 skipped") != std::string::npos);
  // A sample run that this binary made: the sample is checked as it is, nothing added.
  fs::remove(a2c + "/seed1.provenance");
  REQUIRE(run_shell("build/micarl train --config tests/data/short-configs/a2c-CartPole-v1.ini --seed 1 --quiet --out " + a2c +
                    "/seed1.csv 2>/dev/null") == 0);
  CHECK(run_shell(sample) == 0);
  out = read_text(root + "/out");
  CHECK(out.find(a2c + "/seed1.csv: same\n") != std::string::npos);
  CHECK(out.find("dqn-CartPole-v1") == std::string::npos);
  CHECK(out.find("check-results: 1 same, 0 differ, 0 skipped") != std::string::npos);
  fs::remove_all(root);
}

TEST_CASE("make provenance's check writes a provenance file only for a run that comes back the same") {
  const std::string dir = "build/test_write_provenance/runs/a2c-CartPole-v1";
  const std::string stored = "build/test_write_provenance/source";  // a whole run by this binary
  fs::remove_all("build/test_write_provenance");
  fs::create_directories(dir);
  make_short_a2c_run(stored + ".csv");
  fs::copy_file(stored + ".csv", dir + "/seed1.csv");
  const std::string check = "CONFIG_DIR=" + kShortConfigs + " tests/check_results.sh build/micarl --write-provenance " + dir + "/seed1.csv >build/test_write_provenance/out 2>&1";
  CHECK(run_shell(check) == 0);
  CHECK(read_text("build/test_write_provenance/out").find(dir + "/seed1.csv: same") != std::string::npos);
  const std::string written = read_text(dir + "/seed1.provenance");
  CHECK(written.find("stored_as = " + dir + "/seed1.csv") != std::string::npos);
  CHECK(written.find("\nsource_commit = ") != std::string::npos);
  CHECK(written.find("\nwall_seconds = ") != std::string::npos);
  // One that names a build with uncommitted changes is replaced the same way; a clean one stays.
  // (The run made above names this build, clean or not: both kinds are written from it here.)
  auto with_changes = [&](const char* value) {
    std::string text = read_text(stored + ".provenance");
    const std::size_t at = text.find("source_uncommitted_changes = ") + 29;
    return text.replace(at, text.find('\n', at) - at, value);
  };
  std::string dirty = with_changes("yes");
  dirty.replace(dirty.find("source_sha256 = ") + 16, 64, std::string(64, 'a'));
  { std::ofstream(dir + "/seed1.provenance") << dirty; }
  CHECK(run_shell(check) == 0);
  CHECK(read_text(dir + "/seed1.provenance").find("first made by a build with uncommitted changes (source_sha256 " + std::string(64, 'a') + ")") != std::string::npos);
  // (The re-run's own line: this build's, as build-info prints it.)
  run_shell("build/micarl build-info | grep '^source_uncommitted_changes = ' >build/test_write_provenance/changes");
  CHECK(read_text(dir + "/seed1.provenance").find("\n" + read_text("build/test_write_provenance/changes")) != std::string::npos);
  const std::string clean = with_changes("no");
  { std::ofstream(dir + "/seed1.provenance") << clean; }
  CHECK(run_shell(check) == 0);
  CHECK(read_text(dir + "/seed1.provenance") == clean);
  // A run that does not come back the same gets none.
  fs::remove(dir + "/seed1.provenance");
  std::string text = read_text(stored + ".csv");
  const size_t last_row = text.rfind('\n', text.size() - 2) + 1;
  text[text.find(',', last_row) + 1] = text[text.find(',', last_row) + 1] == '9' ? '8' : '9';  // its steps column
  { std::ofstream(dir + "/seed1.csv") << text; }
  CHECK(run_shell(check) != 0);
  CHECK(read_text("build/test_write_provenance/out").find(dir + "/seed1.csv: differs from row 5") != std::string::npos);
  CHECK(!fs::exists(dir + "/seed1.provenance"));
  fs::remove_all("build/test_write_provenance");
}

TEST_CASE("--remake: a run stored before eval_end gets it only when every column it had comes back the same") {
  const std::string root = "build/test_remake";
  const std::string dir = root + "/runs/a2c-CartPole-v1";
  fs::remove_all(root);
  fs::remove_all("build/remake/" + root);
  fs::create_directories(dir);
  make_short_a2c_run(root + "/source.csv");
  // A run as stored before the column existed: the same run without its last column.
  auto without_eval_end = [](const std::string& text) {
    std::string out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) out += line.substr(0, line.rfind(',')) + "\n";
    return out;
  };
  const std::string old_run = without_eval_end(read_text(root + "/source.csv"));
  REQUIRE(old_run.rfind("iteration,steps,reward,eval_reward,loss,entropy,kl,hidden,seconds,loss_last,entropy_last,kl_last\n", 0) == 0);
  // Its provenance: this binary's (the same instruction set), with another commit and wall time.
  auto line_set = [](std::string text, const std::string& key, const std::string& value) {
    const std::size_t at = text.find("\n" + key + " = ") + key.size() + 4;
    return text.replace(at, text.find('\n', at) - at, value);
  };
  const std::string old_provenance =
      line_set(line_set(read_text(root + "/source.provenance"), "source_commit", "0123456789abcdef"), "wall_seconds", "6.5");
  { std::ofstream(dir + "/seed1.csv") << old_run; }
  { std::ofstream(dir + "/seed1.provenance") << old_provenance; }
  const std::string remake = "CONFIG_DIR=" + kShortConfigs + " tests/check_results.sh build/micarl --remake " + dir + "/seed1.csv >" + root + "/out 2>" + root + "/err";
  CHECK(run_shell(remake) == 0);
  CHECK(read_text(root + "/out").find(dir + "/seed1.csv: remade with its new columns (eval_end)") != std::string::npos);
  // Now the stored run is the re-run, eval_end and all; its provenance says what was compared.
  CHECK(without_seconds(dir + "/seed1.csv") == without_seconds(root + "/source.csv"));
  const std::string provenance = read_text(dir + "/seed1.provenance");
  CHECK(provenance.find("# (eval_end).") != std::string::npos);
  CHECK(provenance.find("\nremade_from_source_commit = 0123456789abcdef\n") != std::string::npos);
  CHECK(provenance.find("\nremade_from_wall_seconds = 6.5\n") != std::string::npos);
  CHECK(provenance.find("\nwall_seconds = ") != std::string::npos);
  CHECK(!fs::exists("build/remake/" + dir + "/seed1.csv"));
  // Again: nothing to add.
  CHECK(run_shell(remake) == 0);
  CHECK(read_text(root + "/out").find("nothing to add") != std::string::npos);
  // An old run that does not come back the same (one digit of its last row's steps) is kept as it
  // was, with its provenance; the re-run that differs is left for inspection.
  std::string tampered = old_run;
  const std::size_t last_row = tampered.rfind('\n', tampered.size() - 2) + 1;
  char& digit = tampered[tampered.find(',', last_row) + 1];
  digit = digit == '9' ? '8' : '9';
  { std::ofstream(dir + "/seed1.csv") << tampered; }
  { std::ofstream(dir + "/seed1.provenance") << old_provenance; }
  CHECK(run_shell(remake) != 0);
  CHECK(read_text(root + "/out").find(dir + "/seed1.csv: differs from row 5") != std::string::npos);
  CHECK(read_text(root + "/out").find("kept as it was; the re-run that differs is build/remake/" + dir + "/seed1.csv") != std::string::npos);
  CHECK(read_text(dir + "/seed1.csv") == tampered);
  CHECK(read_text(dir + "/seed1.provenance") == old_provenance);
  fs::remove_all(root);
  fs::remove_all("build/remake/" + root);
}
