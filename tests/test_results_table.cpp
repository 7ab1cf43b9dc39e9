// Reading stored results back: strict parsing and the mean over seeds.
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>

#include "results_table.hpp"
#include "run_log.hpp"

using namespace micarl;

namespace {
std::string write(const std::string& name, const std::string& text) {
  const std::string path = "build/" + name;
  std::ofstream(path) << text;
  return path;
}
std::string header() { return std::string(RunLog::header()) + "\n"; }
}  // namespace

TEST_CASE("a malformed results file is refused with its file and line") {
  const auto bad_number = write("rt_bad.csv", header() + "1,10,1,nan,0.5,nan,nan,0,0.1\n2,20,x,nan,0.5,nan,nan,0,0.2\n");
  CHECK_THROWS_WITH_AS(read_results(bad_number), doctest::Contains("rt_bad.csv:3: column 'reward': 'x' is not a number"), ResultsFileError);
  const auto short_row = write("rt_short.csv", header() + "1,10,1,nan\n");
  CHECK_THROWS_WITH_AS(read_results(short_row), doctest::Contains("rt_short.csv:2: 4 fields"), ResultsFileError);
  const auto empty = write("rt_empty.csv", "");
  CHECK_THROWS_AS(read_results(empty), ResultsFileError);
  CHECK_THROWS_WITH_AS(read_results("build/does-not-exist.csv"), doctest::Contains("does-not-exist.csv: cannot read"), ResultsFileError);
}

TEST_CASE("the mean over seeds: mean and population std per row, NaN skipped") {
  const auto a = write("rt_a.csv", header() + "1,10,1,nan,0.5,nan,nan,0,0.1\n2,20,3,nan,0.25,nan,nan,0,0.2\n");
  const auto b = write("rt_b.csv", header() + "1,10,3,nan,1.5,nan,nan,0,0.1\n2,20,5,nan,0.75,nan,nan,0,0.3\n");
  const ResultsTable mean = mean_over_runs({read_results(a), read_results(b)});
  CHECK(mean.values("reward_mean") == std::vector<double>{2, 4});
  CHECK(mean.values("reward_std") == std::vector<double>{1, 1});
  CHECK(mean.values("loss_mean") == std::vector<double>{1, 0.5});
  CHECK(std::isnan(mean.values("kl_mean")[0]));
  CHECK(mean.values("runs")[1] == 2);
  const auto c = write("rt_c.csv", header() + "1,10,1,nan,0.5,nan,nan,0,0.1\n");
  CHECK_THROWS_WITH_AS(mean_over_runs({read_results(a), read_results(c)}), doctest::Contains("1 rows"), ResultsFileError);

  write_results(mean, "build/rt_mean.csv");
  const ResultsTable back = read_results("build/rt_mean.csv");
  CHECK(back.columns == mean.columns);
  CHECK(back.values("reward_mean") == std::vector<double>{2, 4});
}
