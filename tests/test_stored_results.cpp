// The stored results still come from this code: `make check-results`' cheapest comparison (the
// first rows of one stored MicaRL run and one stored A2C run), so that a change which silently
// invalidates the stored results fails the suite; and the check itself, on a tampered copy.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>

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

TEST_CASE("check-results names the first row that differs, exits 1, and skips another instruction set") {
  const std::string dir = "build/test_check_results/runs/a2c-CartPole-v1";
  fs::remove_all("build/test_check_results");
  fs::create_directories(dir);
  // Row 2 of a copy of a stored run, one digit changed.
  std::ifstream in("results/runs/a2c-CartPole-v1/seed1.csv");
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
  { std::ofstream(dir + "/seed1.provenance") << "compiler = g++ 12.2.0\nmarch = armv8-a\n"; }
  CHECK(run_shell("tests/check_results.sh build/micarl " + dir + "/seed1.csv:3 >build/test_check_results/out 2>&1") == 0);
  CHECK(read_text("build/test_check_results/out").find("skipped (stored by a binary for armv8-a (g++ 12.2.0)") != std::string::npos);
  fs::remove_all("build/test_check_results");
}

TEST_CASE("make provenance's check writes a provenance file only for a run that comes back the same") {
  const std::string dir = "build/test_write_provenance/runs/a2c-CartPole-v1";
  const std::string stored = "results/runs/a2c-CartPole-v1/seed1";
  fs::remove_all("build/test_write_provenance");
  fs::create_directories(dir);
  // Byte equality is expected only on the instruction set the stored run was made for.
  run_shell("build/micarl build-info | grep '^march = ' >build/test_write_provenance/march");
  const std::string stored_march = read_text(stored + ".provenance").substr(read_text(stored + ".provenance").find("\nmarch = ") + 1);
  if (stored_march.rfind(read_text("build/test_write_provenance/march"), 0) != 0) {
    MESSAGE("skipped: " << stored << " was made for another instruction set than this binary's");
    return;
  }
  fs::copy_file(stored + ".csv", dir + "/seed1.csv");
  const std::string check = "tests/check_results.sh build/micarl --write-provenance " + dir + "/seed1.csv >build/test_write_provenance/out 2>&1";
  CHECK(run_shell(check) == 0);
  CHECK(read_text("build/test_write_provenance/out").find(dir + "/seed1.csv: same") != std::string::npos);
  const std::string written = read_text(dir + "/seed1.provenance");
  CHECK(written.find("stored_as = " + dir + "/seed1.csv") != std::string::npos);
  CHECK(written.find("\nsource_commit = ") != std::string::npos);
  CHECK(written.find("\nwall_seconds = ") != std::string::npos);
  // One that names a build with uncommitted changes is replaced the same way; a clean one stays.
  std::string dirty = read_text(stored + ".provenance");
  dirty.replace(dirty.find("source_uncommitted_changes = no"), 31, "source_uncommitted_changes = yes");
  dirty.replace(dirty.find("source_sha256 = ") + 16, 64, std::string(64, 'a'));
  { std::ofstream(dir + "/seed1.provenance") << dirty; }
  CHECK(run_shell(check) == 0);
  CHECK(read_text(dir + "/seed1.provenance").find("first made by a build with uncommitted changes (source_sha256 " + std::string(64, 'a') + ")") != std::string::npos);
  CHECK(read_text(dir + "/seed1.provenance").find("\nsource_uncommitted_changes = no") != std::string::npos);
  fs::copy_file(stored + ".provenance", dir + "/seed1.provenance", fs::copy_options::overwrite_existing);
  CHECK(run_shell(check) == 0);
  CHECK(read_text(dir + "/seed1.provenance") == read_text(stored + ".provenance"));
  // A run that does not come back the same gets none.
  fs::remove(dir + "/seed1.provenance");
  std::string text = read_text(stored + ".csv");
  const size_t last_row = text.rfind('\n', text.size() - 2) + 1;
  text[text.find(',', last_row) + 1] = text[text.find(',', last_row) + 1] == '9' ? '8' : '9';  // its steps column
  { std::ofstream(dir + "/seed1.csv") << text; }
  CHECK(run_shell(check) != 0);
  CHECK(read_text("build/test_write_provenance/out").find(dir + "/seed1.csv: differs from row 100") != std::string::npos);
  CHECK(!fs::exists(dir + "/seed1.provenance"));
  fs::remove_all("build/test_write_provenance");
}
