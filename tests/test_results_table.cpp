// Reading stored results back: strict parsing and the mean over seeds.
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <tuple>

#include "results/results_table.hpp"
#include "io/run_log.hpp"

using namespace micarl;

namespace {
std::string write(const std::string& name, const std::string& text) {
  const std::string path = "build/" + name;
  std::ofstream(path) << text;
  return path;
}
// The headers of files stored before the eval_end column (still read), and of those written now.
std::string header() { return RunLog::header(RunSchema::micarl, false) + "\n"; }
std::string baseline_header() { return RunLog::header(RunSchema::baseline, false) + "\n"; }
std::string header_now() { return RunLog::header(RunSchema::micarl) + "\n"; }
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
  // Two runs: the t interval, mean ± t_{1, 0.975} s / sqrt(2) with s / sqrt(2) = 1 here.
  CHECK(mean.values("reward_ci_low")[0] == doctest::Approx(2 - 12.7062047));
  CHECK(mean.values("reward_ci_high")[1] == doctest::Approx(4 + 12.7062047));
  CHECK(std::isnan(mean.values("kl_ci_low")[0]));
  const auto c = write("rt_c.csv", header() + "1,10,1,nan,0.5,nan,nan,0,0.1\n");
  CHECK_THROWS_WITH_AS(mean_over_runs({read_results(a), read_results(c)}), doctest::Contains("1 rows"), ResultsFileError);

  write_results(mean, "build/rt_mean.csv");
  const ResultsTable back = read_results("build/rt_mean.csv", ResultsKind::mean);
  CHECK(back.columns == mean.columns);
  CHECK(back.values("reward_mean") == std::vector<double>{2, 4});
  // A mean is not a run, and a run is not a mean.
  CHECK_THROWS_WITH_AS(read_results("build/rt_mean.csv"), doctest::Contains("rt_mean.csv:1: not the header of a run"), ResultsFileError);
  CHECK_THROWS_WITH_AS(read_results(a, ResultsKind::mean), doctest::Contains("rt_a.csv:1: not the header of a mean over runs"),
                       ResultsFileError);
}

TEST_CASE("the baselines' files: three more columns, carried through the mean; never averaged with the old ones") {
  const auto a = write("rt_bl_a.csv", baseline_header() + "1,10,1,2,0.5,0.9,0.01,256,0.1,0.25,0.8,0.02\n"
                                                          "2,20,3,4,0.25,0.7,0.03,256,0.2,0.5,0.6,nan\n");
  const auto b = write("rt_bl_b.csv", baseline_header() + "1,10,3,2,1.5,0.9,0.01,256,0.1,0.75,0.6,0.04\n"
                                                          "2,20,5,4,0.75,0.7,0.03,256,0.3,1.5,0.4,0.01\n");
  const ResultsTable run = read_results(a);
  CHECK(run.columns.size() == 12);
  CHECK(run.values("loss_last") == std::vector<double>{0.25, 0.5});
  const ResultsTable mean = mean_over_runs({run, read_results(b)});
  CHECK(mean.columns == mean_columns(run.columns));
  CHECK(mean.columns[mean.columns.size() - 13] == "loss_last_mean");  // after seconds_ci_high, before runs
  CHECK(mean.values("loss_last_mean") == std::vector<double>{0.5, 1});
  CHECK(mean.values("loss_last_std") == std::vector<double>{0.25, 0.5});
  CHECK(mean.values("entropy_last_mean")[0] == doctest::Approx(0.7));
  CHECK(mean.values("kl_last_mean")[1] == 0.01);  // NaN skipped, as in the other columns
  CHECK(mean.values("loss_mean") == std::vector<double>{1, 0.5});
  write_results(mean, "build/rt_bl_mean.csv");
  CHECK(read_results("build/rt_bl_mean.csv", ResultsKind::mean).columns == mean.columns);

  // A baseline run stored before the _last columns (MicaRL's nine) is still read, not averaged with a newer one.
  const auto old = write("rt_bl_old.csv", header() + "1,10,1,2,0.5,0.9,0.01,256,0.1\n2,20,3,4,0.25,0.7,0.03,256,0.2\n");
  CHECK(read_results(old).columns.size() == 9);
  CHECK_THROWS_WITH_AS(mean_over_runs({run, read_results(old)}),
                       doctest::Contains("rt_bl_old.csv: its columns 'iteration,steps,reward,eval_reward,loss,entropy,kl,hidden,seconds' "
                                         "differ from those of build/rt_bl_a.csv 'iteration,steps,reward,eval_reward,loss,entropy,kl,"
                                         "hidden,seconds,loss_last,entropy_last,kl_last': runs with other columns cannot be averaged"),
                       ResultsFileError);
}

TEST_CASE("a header that is neither MicaRL's nor the baselines' is refused, naming both") {
  const std::string row9 = "1,10,1,nan,0.5,nan,nan,0,0.1\n", row12 = "1,10,1,nan,0.5,nan,nan,0,0.1,0.5,nan,nan\n";
  for (const auto& [name, text] : std::vector<std::pair<std::string, std::string>>{
           {"rt_h_short.csv", "iteration,steps,reward\n1,10,1\n"},
           {"rt_h_order.csv", "iteration,steps,reward,eval_reward,loss,entropy,kl,hidden,loss_last,entropy_last,kl_last,seconds\n" + row12},
           {"rt_h_partial.csv", "iteration,steps,reward,eval_reward,loss,entropy,kl,hidden,seconds,loss_last\n1,10,1,nan,0.5,nan,nan,0,0.1,0.5\n"},
           {"rt_h_renamed.csv", "iteration,steps,reward,eval_reward,loss,entropy,kl,hidden,time\n" + row9},
           {"rt_h_extra.csv", "iteration,steps,reward,eval_reward,loss,entropy,kl,hidden,seconds,loss_last,entropy_last,kl_last,more\n"
                              "1,10,1,nan,0.5,nan,nan,0,0.1,0.5,nan,nan,1\n"}}) {
    CAPTURE(name);
    const auto path = write(name, text);
    const std::string first_line = text.substr(0, text.find('\n'));
    CHECK_THROWS_WITH_AS(read_results(path), doctest::Contains((name + ":1: not the header of a run: '" + first_line + "'").c_str()),
                         ResultsFileError);
    CHECK_THROWS_WITH_AS(read_results(path),
                         doctest::Contains(("(expected MicaRL's (and the oldest baselines') '" + RunLog::header() +
                                            "' or the baselines' '" + RunLog::header(RunSchema::baseline) +
                                            "' or MicaRL's (and the oldest baselines') without eval_end '" +
                                            RunLog::header(RunSchema::micarl, false) + "' or the baselines' without eval_end '" +
                                            RunLog::header(RunSchema::baseline, false) + "')")
                                               .c_str()),
                         ResultsFileError);
  }
  CHECK(read_results(write("rt_h_micarl.csv", header() + row9)).rows.size() == 1);
  CHECK(read_results(write("rt_h_baseline.csv", baseline_header() + row12)).rows.size() == 1);
  // Twelve fields under the nine-column header (or the reverse) are refused at their line.
  CHECK_THROWS_WITH_AS(read_results(write("rt_h_fields.csv", header() + row12)), doctest::Contains("rt_h_fields.csv:2: 12 fields, the header has 9"),
                       ResultsFileError);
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

TEST_CASE("the authors' files (ResultsKind::any): any header of names, the same strict numbers") {
  const auto anchor = write("rt_anchor.csv", "row,reward_MicaRL,kl_A2C\r\n1,23.77,5.5769e-05\r\n2,21.42,nan\r\n");
  const ResultsTable t = read_results(anchor, ResultsKind::any);
  CHECK(t.values("reward_MicaRL") == std::vector<double>{23.77, 21.42});
  CHECK(std::isnan(t.values("kl_A2C")[1]));
  CHECK_THROWS_WITH_AS(read_results(anchor), doctest::Contains("bad column name 'reward_MicaRL'"), ResultsFileError);
  const auto bad = write("rt_anchor_bad.csv", "row,reward_MicaRL\n1,-\n");
  CHECK_THROWS_WITH_AS(read_results(bad, ResultsKind::any), doctest::Contains("rt_anchor_bad.csv:2: column 'reward_MicaRL'"), ResultsFileError);
}

TEST_CASE("eval_end: the last column of the files written now; runs with and without it averaged over the columns they share") {
  CHECK(RunLog::header() == RunLog::header(RunSchema::micarl, false) + ",eval_end");
  CHECK(RunLog::header(RunSchema::baseline) == RunLog::header(RunSchema::baseline, false) + ",eval_end");
  const auto now = write("rt_end_now.csv", header_now() + "1,10,1,nan,0.5,nan,nan,0,0.1,7\n2,20,3,nan,0.25,nan,nan,0,0.2,9\n");
  const auto now2 = write("rt_end_now2.csv", header_now() + "1,10,3,nan,1.5,nan,nan,0,0.1,8\n2,20,5,nan,0.75,nan,nan,0,0.3,nan\n");
  const auto old = write("rt_end_old.csv", header() + "1,10,3,nan,1.5,nan,nan,0,0.1\n2,20,5,nan,0.75,nan,nan,0,0.3\n");
  const ResultsTable run = read_results(now);
  CHECK(run.values("eval_end") == std::vector<double>{7, 9});
  // Both with it: eval_end is averaged like any column (NaN skipped).
  const ResultsTable both = mean_over_runs({run, read_results(now2)});
  CHECK(both.columns == mean_columns(run.columns));
  CHECK(both.values("eval_end_mean") == std::vector<double>{7.5, 9});
  // One without it: the other columns are averaged, eval_end is left out (whichever comes first).
  for (const auto& order : {std::vector<std::string>{now, old}, std::vector<std::string>{old, now}}) {
    const ResultsTable mixed = mean_over_runs({read_results(order[0]), read_results(order[1])});
    CHECK(mixed.columns == mean_columns(read_results(old).columns));
    CHECK(mixed.values("reward_mean") == std::vector<double>{2, 4});
    write_results(mixed, "build/rt_end_mixed_mean.csv");
    CHECK(read_results("build/rt_end_mixed_mean.csv", ResultsKind::mean).columns == mixed.columns);
  }
  write_results(both, "build/rt_end_mean.csv");
  CHECK(read_results("build/rt_end_mean.csv", ResultsKind::mean).values("eval_end_mean")[0] == 7.5);
  // A MicaRL file with eval_end is still never averaged with a baseline's.
  const auto baseline = write("rt_end_bl.csv", RunLog::header(RunSchema::baseline) + "\n1,10,1,2,0.5,0.9,0.01,256,0.1,0.25,0.8,0.02,3\n"
                                                                                   "2,20,3,4,0.25,0.7,0.03,256,0.2,0.5,0.6,nan,4\n");
  CHECK(read_results(baseline).values("eval_end") == std::vector<double>{3, 4});
  CHECK_THROWS_WITH_AS(mean_over_runs({run, read_results(baseline)}), doctest::Contains("runs with other columns cannot be averaged"),
                       ResultsFileError);
}
