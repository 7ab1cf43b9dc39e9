// The experiment registry (configs/experiments.mk): read as make reads it, and the only place a
// configuration list is written (tests/no_literal_lists.sh, which must fail on a list typed elsewhere).
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_helpers.hpp"
#include "results/claims.hpp"
#include "results/registry.hpp"

namespace fs = std::filesystem;
using micarl::testing::read_text;
using micarl::testing::run_shell;

TEST_CASE("the registry: key = value lines, a # comment to the end of a line, words and numbers") {
  const std::string dir = "build/test_registry";
  fs::remove_all(dir);
  fs::create_directories(dir);
  { std::ofstream(dir + "/r.mk") << "# a comment\n\nseeds = 1 2  3   # three of them\nsweep_eta = 0.01 5\nword = one\nbad = 1 x\n"; }
  const micarl::ExperimentRegistry r = micarl::read_registry(dir + "/r.mk");
  CHECK(r.numbers("seeds") == std::vector<int>{1, 2, 3});
  CHECK(r.words("sweep_eta") == std::vector<std::string>{"0.01", "5"});
  CHECK(r.word("word") == "one");
  CHECK_THROWS_WITH_AS(r.words("missing"), ("registry " + dir + "/r.mk: no missing").c_str(), std::invalid_argument);
  CHECK_THROWS_WITH_AS(r.numbers("bad"), ("registry " + dir + "/r.mk: bad holds 'x', not a whole number").c_str(),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(r.word("seeds"), ("registry " + dir + "/r.mk: seeds must be one word").c_str(), std::invalid_argument);
  CHECK_THROWS_AS(micarl::read_registry(dir + "/none.mk"), std::invalid_argument);
  { std::ofstream(dir + "/bad.mk") << "envs = CartPole-v1\nnot a line\n"; }
  CHECK_THROWS_WITH_AS(micarl::read_registry(dir + "/bad.mk"), ("registry " + dir + "/bad.mk:2: not a key = value line").c_str(),
                       std::invalid_argument);
  fs::remove_all(dir);
}

TEST_CASE("make stops, naming the key, when the registry lacks one that names are composed from") {
  const std::string dir = "build/test_registry_keys";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ifstream in("configs/experiments.mk");
  std::ofstream out(dir + "/experiments.mk");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("sweep_seed", 0) != 0) out << line << "\n";
  out.close();
  REQUIRE(run_shell("MAKEFLAGS= MFLAGS= make -s --no-print-directory CONFIG_DIR=" + dir + " print-registry > " + dir +
                    "/out 2>&1") != 0);
  CHECK(read_text(dir + "/out").find(dir + "/experiments.mk has no 'sweep_seed = ...' line") != std::string::npos);
  // A value on make's command line stands in for the key.
  CHECK(run_shell("MAKEFLAGS= MFLAGS= make -s --no-print-directory CONFIG_DIR=" + dir + " SWEEP_SEED=1 print-registry > " + dir +
                  "/out 2>&1") == 0);
  // With the key back, the same command works.
  std::ofstream(dir + "/experiments.mk", std::ios::app) << "sweep_seed = 1\n";
  CHECK(run_shell("MAKEFLAGS= MFLAGS= make -s --no-print-directory CONFIG_DIR=" + dir + " print-registry > " + dir + "/out 2>&1") == 0);
  fs::remove_all(dir);
}

TEST_CASE("the package's registry gives the claims every list, as make reads it") {
  micarl::ClaimInputs in;
  micarl::apply_registry(in, micarl::read_registry("configs/experiments.mk"));
  // The Makefile's view of the same file (make print-registry: one variable a line).
  REQUIRE(run_shell("MAKEFLAGS= MFLAGS= make -s --no-print-directory print-registry > build/test_registry.make 2>&1") == 0);
  const std::string make = read_text("build/test_registry.make");
  const auto joined = [](const auto& list) {
    std::string s;
    for (const auto& x : list) {
      std::ostringstream w;
      w << x;
      s += (s.empty() ? "" : " ") + w.str();
    }
    return s;
  };
  CHECK(make.find("ENVS = " + joined(in.envs) + "\n") != std::string::npos);
  CHECK(make.find("SEEDS = " + joined(in.seeds) + "\n") != std::string::npos);
  CHECK(make.find("MORE_SEEDS = " + joined(in.later_seeds) + "\n") != std::string::npos);
  CHECK(make.find("SWEEP_N = " + joined(in.sweep_n) + "\n") != std::string::npos);
  CHECK(make.find("SWEEP_ETA = " + joined(in.sweep_eta) + "\n") != std::string::npos);
  CHECK(make.find("SWEEP_E = " + joined(in.sweep_epochs) + "\n") != std::string::npos);
  CHECK(make.find("SWEEP_SEED = " + std::to_string(in.sweep_seed) + "\n") != std::string::npos);
  for (const auto& env : in.envs) CHECK(make.find("BEST_" + env + " = " + in.best.at(env) + "\n") != std::string::npos);
  CHECK(make.find("compared = " + joined(in.ablations) + "\n") != std::string::npos);
  // make runs' configurations (the report's status line counts their seeds 6-10): the same set.
  const auto words_of = [&make](const std::string& var) {
    const size_t at = make.find("\n" + var + " = ");  // a line of its own (MAIN_CONFIGS ends in N_CONFIGS)
    REQUIRE(at != std::string::npos);
    const size_t from = at + var.size() + 4;
    std::istringstream line(make.substr(from, make.find('\n', from) - from));
    std::vector<std::string> w;
    for (std::string x; line >> x;) w.push_back(x);
    return w;
  };
  std::vector<std::string> from_make = words_of("MAIN_CONFIGS"), n_configs = words_of("N_CONFIGS");
  from_make.insert(from_make.end(), n_configs.begin(), n_configs.end());
  std::sort(from_make.begin(), from_make.end());
  from_make.erase(std::unique(from_make.begin(), from_make.end()), from_make.end());
  std::vector<std::string> ours = micarl::paper_run_configurations(in);
  std::sort(ours.begin(), ours.end());
  CHECK(ours.size() == 20);
  CHECK(ours == from_make);
  std::remove("build/test_registry.make");
}

TEST_CASE("no literal configuration list outside the registry; the check fails on one typed into a reader") {
  REQUIRE(run_shell("tests/no_literal_lists.sh > build/test_literal_lists.out 2>&1") == 0);
  CHECK(read_text("build/test_literal_lists.out").find("no literal configuration list") != std::string::npos);

  // A copy of the readers, then a list typed into three of them: each named by file and line,
  // and a list in a comment (prose) not.
  const std::string root = "build/test_literal_lists";
  fs::remove_all(root);
  for (const char* dir : {"configs", "figures", "src/results", "tests", "scripts", "paper"}) fs::create_directories(root + "/" + dir);
  for (const char* file : {"configs/experiments.mk", "Makefile", "figures/n.gp", "src/results/claims.hpp", "tests/check_results.sh",
                           "paper/blocks.sh"})
    fs::copy_file(file, root + "/" + file);
  REQUIRE(run_shell("tests/no_literal_lists.sh " + root + " > " + root + ".out 2>&1") == 0);
  const auto append = [&](const std::string& file, const std::string& line) {
    std::ofstream(root + "/" + file, std::ios::app) << line << "\n";
    return static_cast<int>(micarl::testing::read_lines(root + "/" + file).size());
  };
  append("figures/n.gp", "# envs = \"CartPole-v1 Acrobot-v1\" (a comment: prose)");
  const int gp = append("figures/n.gp", "envs = \"CartPole-v1 Acrobot-v1\"");
  const int hpp = append("src/results/claims.hpp", "inline const std::vector<int> kSeeds = {1, 2, 3, 4, 5};");
  const int mk = append("Makefile", "SWEEP_ETA := 0.01 0.1 0.5 1 5");
  const int sh = append("tests/check_results.sh", "for seed in 6 7 8 9 10; do :; done");
  const int blocks = append("paper/blocks.sh", "finals='zoom micarl-CartPole-v1-n10-eta0.1 a2c-CartPole-v1 micarl-Acrobot-v1-n50-eta1'");
  const int fifteen = append("paper/blocks.sh", "it = substr(part, RSTART + 15, RLENGTH - 15)");  // "15" is not the list "1 5"
  CHECK(run_shell("tests/no_literal_lists.sh " + root + " > " + root + ".out 2>&1") == 1);
  const std::string out = read_text(root + ".out");
  CAPTURE(out);
  CHECK(out.find("figures/n.gp:" + std::to_string(gp) + ": two environments of the registry's envs") != std::string::npos);
  CHECK(out.find("figures/n.gp:" + std::to_string(gp - 1) + ":") == std::string::npos);
  CHECK(out.find("src/results/claims.hpp:" + std::to_string(hpp) + ": ") != std::string::npos);
  CHECK(out.find("Makefile:" + std::to_string(mk) + ": the registry's sweep_eta") != std::string::npos);
  CHECK(out.find("tests/check_results.sh:" + std::to_string(sh) + ": ") != std::string::npos);
  CHECK(out.find("paper/blocks.sh:" + std::to_string(blocks) + ": two environments of the registry's envs") != std::string::npos);
  CHECK(out.find("paper/blocks.sh:" + std::to_string(fifteen) + ":") == std::string::npos);
  CHECK(out.find("no_literal_lists: 5 literal configuration lists") != std::string::npos);
  fs::remove_all(root);
  std::remove((root + ".out").c_str());
  std::remove("build/test_literal_lists.out");
}

TEST_CASE("test-portable's view of this build's instruction set is the compiler's own") {
  // make print-build-avx512: 1 when the default build's flags give AVX-512 (the AVX-512 kernels),
  // so that test-portable builds the portable kernels apart; 0 when that build has them already.
  REQUIRE(run_shell("MAKEFLAGS= MFLAGS= make -s --no-print-directory print-build-avx512 > build/test_build_avx512.out 2>&1") == 0);
#ifdef __AVX512F__
  CHECK(read_text("build/test_build_avx512.out") == "1\n");
#else
  CHECK(read_text("build/test_build_avx512.out") == "0\n");
#endif
  CHECK_FALSE(fs::exists("null.d"));  // the check leaves no dependency file behind
}
