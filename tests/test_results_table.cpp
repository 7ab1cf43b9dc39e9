// Reading stored results back: strict parsing and the mean over seeds.
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <tuple>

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
  CHECK_THROWS_WITH_AS(read_results(bad_number), doctest::Contains("rt_bad.csv:3: column 'reward': 'x' is not a finite number"), ResultsFileError);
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
  // Two runs: the bootstrap means are a, b or their midpoint, so the interval is [a, b].
  CHECK(mean.values("reward_ci_low") == std::vector<double>{1, 3});
  CHECK(mean.values("reward_ci_high") == std::vector<double>{3, 5});
  CHECK(std::isnan(mean.values("kl_ci_low")[0]));
  const auto c = write("rt_c.csv", header() + "1,10,1,nan,0.5,nan,nan,0,0.1\n");
  CHECK_THROWS_WITH_AS(mean_over_runs({read_results(a), read_results(c)}), doctest::Contains("1 rows"), ResultsFileError);

  write_results(mean, "build/rt_mean.csv");
  const ResultsTable back = read_results("build/rt_mean.csv");
  CHECK(back.columns == mean.columns);
  CHECK(back.values("reward_mean") == std::vector<double>{2, 4});
}

TEST_CASE("the results reader refuses non-finite numbers, padded fields and a last line cut short") {
  const std::string row1 = "1,10,1,nan,0.5,nan,nan,0,0.1\n";
  for (const auto& [name, text, message] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"rt_inf.csv", header() + "1,10,inf,nan,0.5,nan,nan,0,0.1\n", "rt_inf.csv:2: column 'reward': 'inf' is not a finite number"},
           {"rt_huge.csv", header() + "1,10,1e999,nan,0.5,nan,nan,0,0.1\n", "rt_huge.csv:2: column 'reward': '1e999' is not a finite number"},
           {"rt_space.csv", header() + "1,10, 1,nan,0.5,nan,nan,0,0.1\n", "rt_space.csv:2: column 'reward': ' 1' is not a finite number"},
           {"rt_hex.csv", header() + "1,10,0x10,nan,0.5,nan,nan,0,0.1\n", "rt_hex.csv:2: column 'reward': '0x10' is not a finite number"},
           {"rt_cr.csv", header() + "1,10,1,nan,0.5,nan,nan,0,0.1\r\n", "rt_cr.csv:2: column 'seconds': '0.1\\x0D' is not a finite number"},
           {"rt_cut.csv", header() + row1 + "2,20,3,nan,0.25,nan,nan,0,0.", "rt_cut.csv:3: the last line has no final newline"},
           {"rt_cut_field.csv", header() + row1 + "2,20,3,nan,0.25,nan\n", "rt_cut_field.csv:3: 6 fields, the header has 9"},
           {"rt_header.csv", "iteration,steps\xff\n1,2\n", "rt_header.csv:1: bad column name 'steps\\xFF'"}}) {
    CAPTURE(name);
    const auto path = write(name, text);
    CHECK_THROWS_WITH_AS(read_results(path), doctest::Contains(message.c_str()), ResultsFileError);
  }
  CHECK(read_results(write("rt_fine.csv", header() + row1 + "2,20,-3.5e-2,nan,1E3,nan,nan,0,0.2\n")).rows.size() == 2);
  CHECK_THROWS_WITH_AS(read_results("build"), doctest::Contains("build: is a directory"), ResultsFileError);
}
