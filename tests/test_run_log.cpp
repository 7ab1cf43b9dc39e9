// The results file: header, atomic completion, divergence stops.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "cli_helpers.hpp"
#include "io/provenance.hpp"
#include "io/run_log.hpp"

using namespace micarl;

namespace {
bool exists(const std::string& path) { return std::ifstream(path).good(); }
std::string temporary(const std::string& path) { return path + ".partial." + std::to_string(getpid()); }
// Row 1 after 10 steps: reward 9.5, no evaluation, loss 0.25; the rest as RunRow leaves it.
RunRow first_row() { return RunRow{1, 10, 9.5, kNotApplicable, 0.25}; }
}  // namespace

TEST_CASE("a results file appears under its name only when the run is complete") {
  const std::string path = "build/test_run_log.csv";
  std::remove(path.c_str());
  {
    RunLog log(path, "test", 2, /*quiet=*/true);
    log.add(first_row());
    CHECK_FALSE(exists(path));
    CHECK(exists(temporary(path)));
    CHECK(exists(path + ".lock"));
    log.finish();
  }
  CHECK(exists(path));
  CHECK_FALSE(exists(temporary(path)));
  CHECK_FALSE(exists(path + ".lock"));
  const std::string text = micarl::testing::read_text(path);
  CHECK(text.rfind(std::string(RunLog::header()) + "\n1,10,9.5,nan,0.25,nan,nan,0,", 0) == 0);
  std::remove(path.c_str());
}

TEST_CASE("MicaRL's nine columns; the baselines' add the window's last update after seconds; eval_end ends both") {
  CHECK(RunLog::header(RunSchema::micarl, false) == "iteration,steps,reward,eval_reward,loss,entropy,kl,hidden,seconds");
  CHECK(RunLog::header() == "iteration,steps,reward,eval_reward,loss,entropy,kl,hidden,seconds,eval_end");
  CHECK(RunLog::header(RunSchema::baseline) ==
        RunLog::header(RunSchema::micarl, false) + ",loss_last,entropy_last,kl_last,eval_end");
  const std::string path = "build/test_run_log_baseline.csv";
  {
    RunLog log(path, "test", 1, true, nullptr, RunSchema::baseline);
    RunRow row = first_row();
    row.entropy = 0.5;
    row.kl = 0.125;
    row.loss_last = 0.75;
    row.kl_last = 0.0625;  // entropy_last: nan
    row.eval_end = 123.5;
    log.add(row);
    log.finish();
  }
  const auto lines = micarl::testing::read_lines(path);
  REQUIRE(lines.size() == 2);
  CHECK(lines[0] == RunLog::header(RunSchema::baseline));
  CHECK(lines[1].rfind("1,10,9.5,nan,0.25,0.5,0.125,0,", 0) == 0);
  CHECK(lines[1].substr(lines[1].size() - 22) == ",0.75,nan,0.0625,123.5");
  CHECK(micarl::testing::split_fields(lines[1]).size() == 13);
  std::remove(path.c_str());
  std::remove(provenance_path(path).c_str());
}

TEST_CASE("a diverging row stops the run and leaves a stored result untouched") {
  const std::string path = "build/test_run_log_kept.csv";
  { std::ofstream(path) << "stored\n"; }
  {
    RunLog log(path, "test", 2, true);
    RunRow row;
    row.iteration = 1;
    row.loss = std::nan("");
    CHECK_THROWS_AS(log.add(row), Divergence);
    row.loss = 1;
    row.reward = INFINITY;
    CHECK_THROWS_AS(log.add(row), Divergence);
    row.reward = 1;
    row.loss_last = INFINITY;
    CHECK_THROWS_AS(log.add(row), Divergence);
  }
  CHECK(micarl::testing::read_text(path) == "stored\n");
  CHECK_FALSE(exists(temporary(path)));  // the failed run removed its own temporary
  CHECK_FALSE(exists(path + ".lock"));
  std::remove(path.c_str());
}

#include "common/episode_returns.hpp"

TEST_CASE("the reward column is the mean of the last 20 completed episodes over all copies") {
  EpisodeReturns returns(2, 20);
  CHECK(std::isnan(returns.mean()));
  for (int e = 0; e < 25; ++e) {  // copy 0: episodes of return e (three steps each)
    returns.add(0, 1.0, false);
    returns.add(0, e - 2.0, false);
    returns.add(0, 1.0, true);
  }
  returns.add(1, 1000.0, false);  // an unfinished episode does not count
  CHECK(returns.episodes() == 25);
  CHECK(returns.mean() == doctest::Approx((5 + 24) / 2.0));  // episodes 5..24
  returns.add(1, 0.0, true);
  CHECK(returns.mean() == doctest::Approx((6 + 24) * 19 / 2.0 / 20 + 1000.0 / 20));
}

TEST_CASE("the ETA weighs the rows to come by their cost") {
  const auto same = [](long) { return 1.0; };
  const auto growing = [](long k) { return static_cast<double>(k); };
  CHECK(RunLog::eta_seconds(10.0, 1, 4, same) == doctest::Approx(30.0));
  CHECK(RunLog::eta_seconds(10.0, 1, 4, growing) == doctest::Approx(90.0));  // rows 2-4 cost 9 times row 1
  CHECK(RunLog::eta_seconds(60.0, 3, 4, growing) == doctest::Approx(40.0));  // row 4 costs 4/6 of rows 1-3
  CHECK(RunLog::eta_seconds(5.0, 4, 4, growing) == 0.0);
}
