// `micarl summarize`: what the figures and the report read from the stored runs.
//   micarl summarize --out MEAN.csv RUN.csv...
//       the mean curve of one configuration's seeds, row by row (mean, std and the bootstrap
//       interval of the mean), and on standard output each measured column's final value per
//       seed with its mean, median, IQM and 95% bootstrap interval;
//   micarl summarize --compare X_DIR Y_DIR
//       two configurations' final values compared: X - Y and P(X > Y) with their intervals;
//   micarl summarize --final FINAL.csv [--seeds-out SEEDS.csv] [--latex TABLE.tex] [--results DIR]
//       the final values of every configuration stored under DIR/runs: one row per
//       configuration in FINAL.csv (mean, median, IQM, and the 95% bootstrap intervals of the
//       mean and of the IQM), one row per seed in SEEDS.csv (for the final-value figure).
#include <boost/program_options.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <regex>

#include "command_line.hpp"
#include "input_checks.hpp"
#include "latex.hpp"
#include "output_file.hpp"
#include "results_table.hpp"
#include "run_log.hpp"
#include "seed_statistics.hpp"
#include "summarize_command.hpp"

namespace micarl {

namespace {

// The columns whose final value is summarised, in the order of the tables.
const std::vector<std::string> kFinalColumns = {"reward", "eval_reward", "loss", "entropy", "kl"};

std::string directory_name(const std::string& path) {
  const std::filesystem::path p(path);
  return p.has_parent_path() ? p.parent_path().filename().string() : std::string(".");
}

// The final value of `column` in every run (NaN where a run has none), and its summary over the
// runs that have one.
struct FinalColumn {
  std::vector<double> per_run;
  SeedSummary summary;
  bool defined = false;  // some run has a value
};
FinalColumn final_column(const std::vector<ResultsTable>& runs, const std::string& column) {
  FinalColumn f;
  std::vector<double> present;
  for (const auto& run : runs) {
    const double x = final_value(run, column);
    f.per_run.push_back(x);
    if (!std::isnan(x)) present.push_back(x);
  }
  f.defined = !present.empty();
  if (f.defined) f.summary = summarize_seeds(present);
  if (present.size() < 2) f.summary.mean_interval = f.summary.iqm_interval = {NAN, NAN};  // no spread to resample
  return f;
}

void print_final_values(const std::string& config, const std::vector<ResultsTable>& runs) {
  std::printf("%s (%zu runs): final values (each run's mean over its last %ld rows)\n", config.c_str(), runs.size(), kFinalRows);
  for (const auto& column : kFinalColumns) {
    const FinalColumn f = final_column(runs, column);
    if (!f.defined) continue;
    std::string seeds;
    for (double x : f.per_run) seeds += " " + csv_number(x);
    std::printf("  %-11s per run%s | mean %s, median %s, IQM %s, 95%% interval of the mean [%s, %s]\n", column.c_str(),
                seeds.c_str(), csv_number(f.summary.mean).c_str(), csv_number(f.summary.median).c_str(),
                csv_number(f.summary.iqm).c_str(), csv_number(f.summary.mean_interval.low).c_str(),
                csv_number(f.summary.mean_interval.high).c_str());
  }
}

// The seedK.csv files directly in DIR, in seed order.
std::vector<std::pair<int, std::string>> seed_files_in(const std::filesystem::path& dir) {
  static const std::regex seed_file("seed([0-9]+)\\.csv");
  std::vector<std::pair<int, std::string>> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    std::smatch m;
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && std::regex_match(name, m, seed_file)) files.emplace_back(std::stoi(m[1]), entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Every configuration under RUNS_DIR: a directory holding seedK.csv files (the sweep's are one
// level deeper), named by its path below RUNS_DIR, with its runs in seed order.
std::map<std::string, std::vector<std::pair<int, std::string>>> stored_configurations(const std::string& runs_dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(runs_dir)) throw std::invalid_argument("--results: no directory " + runs_dir);
  std::map<std::string, std::vector<std::pair<int, std::string>>> found;
  for (const auto& entry : fs::recursive_directory_iterator(runs_dir))
    if (entry.is_directory()) {
      auto files = seed_files_in(entry.path());
      if (!files.empty()) found[fs::relative(entry.path(), runs_dir).generic_string()] = std::move(files);
    }
  return found;
}

// "x [low, high]" with 4 significant digits, for the LaTeX table.
std::string with_interval(double x, const Interval& i) {
  char buf[96];
  if (std::isnan(i.low))
    std::snprintf(buf, sizeof buf, "%.4g", x);
  else
    std::snprintf(buf, sizeof buf, "%.4g [%.4g, %.4g]", x, i.low, i.high);
  return buf;
}

void write_final_tables(const std::string& results_dir, const std::string& final_path, const std::string& seeds_path,
                        const std::string& latex_path) {
  std::string latex = "% Generated by `build/micarl summarize --final --latex` from results/runs: do not edit.\n"
                      "\\begin{longtable}{@{}lrllll@{}}\n\\toprule configuration & runs & reward & IQM & "
                      "evaluation reward & loss \\\\ \\midrule\\endhead\n";
  std::string table = "config,runs";
  for (const auto& c : kFinalColumns)
    for (const char* stat : {"mean", "median", "iqm", "ci_low", "ci_high", "iqm_ci_low", "iqm_ci_high"})
      table += "," + c + "_" + stat;
  table += "\n";
  std::string seeds = "config,seed";
  for (const auto& c : kFinalColumns) seeds += "," + c;
  seeds += "\n";
  for (const auto& [config, files] : stored_configurations(results_dir + "/runs")) {
    std::vector<ResultsTable> runs;
    for (const auto& [seed, path] : files) runs.push_back(read_results(path));  // malformed: an error naming the file
    std::vector<FinalColumn> columns;
    for (const auto& c : kFinalColumns) columns.push_back(final_column(runs, c));
    table += config + "," + std::to_string(runs.size());
    for (const auto& f : columns)
      for (double x : {f.summary.mean, f.summary.median, f.summary.iqm, f.summary.mean_interval.low, f.summary.mean_interval.high,
                       f.summary.iqm_interval.low, f.summary.iqm_interval.high})
        table += "," + csv_number(f.defined ? x : NAN);
    table += "\n";
    if (config.rfind("sweep/", 0) != 0) {  // the sweep's 120 settings stay in final.csv only
      const SeedSummary& reward = columns[0].summary;
      latex += "\\texttt{" + latex_text(config) + "} & " + std::to_string(runs.size()) + " & " +
               with_interval(reward.mean, reward.mean_interval) + " & " + with_interval(reward.iqm, reward.iqm_interval) +
               " & " + with_interval(columns[1].summary.mean, columns[1].summary.mean_interval) + " & " +
               with_interval(columns[2].summary.mean, columns[2].summary.mean_interval) + " \\\\\n";
    }
    for (size_t r = 0; r < runs.size(); ++r) {
      seeds += config + "," + std::to_string(files[r].first);
      for (const auto& f : columns) seeds += "," + csv_number(f.per_run[r]);
      seeds += "\n";
    }
  }
  write_file_atomically(final_path, table);
  if (!seeds_path.empty()) write_file_atomically(seeds_path, seeds);
  if (!latex_path.empty()) write_file_atomically(latex_path, latex + "\\bottomrule\n\\end{longtable}\n");
}

// Two configurations' final values, column by column: X - Y with its interval and P(X > Y).
void print_comparison(const std::string& x_dir, const std::string& y_dir) {
  std::vector<ResultsTable> x, y;
  for (const auto& [dir, runs] : {std::pair{x_dir, &x}, std::pair{y_dir, &y}}) {
    if (!std::filesystem::is_directory(dir)) throw std::invalid_argument("--compare: no directory " + dir);
    const auto files = seed_files_in(dir);
    if (files.empty()) throw std::invalid_argument("--compare: no seedK.csv in " + dir);
    for (const auto& [seed, path] : files) runs->push_back(read_results(path));
  }
  std::printf("X = %s (%zu runs), Y = %s (%zu runs): final values, X - Y and P(X > Y), 95%% bootstrap intervals\n",
              x_dir.c_str(), x.size(), y_dir.c_str(), y.size());
  for (const auto& column : kFinalColumns) {
    const FinalColumn fx = final_column(x, column), fy = final_column(y, column);
    if (!fx.defined || !fy.defined) continue;
    const Comparison c = compare_seeds(fx.summary.values, fy.summary.values);
    std::printf("  %-11s X %s, Y %s | X - Y %s [%s, %s] | P(X > Y) %s [%s, %s]\n", column.c_str(),
                csv_number(fx.summary.mean).c_str(), csv_number(fy.summary.mean).c_str(), csv_number(c.difference).c_str(),
                csv_number(c.difference_interval.low).c_str(), csv_number(c.difference_interval.high).c_str(),
                csv_number(c.improvement).c_str(), csv_number(c.improvement_interval.low).c_str(),
                csv_number(c.improvement_interval.high).c_str());
  }
}

}  // namespace

int summarize_command(int argc, char** argv) {
  namespace po = boost::program_options;
  std::string out, final_table, seeds_out, latex_out, results = "results";
  std::vector<std::string> runs;
  po::options_description options("micarl summarize: what the figures and the report read from the stored runs");
  options.add_options()("help,h", "this list")("out", po::value(&out), "mean curve CSV of the RUN.csv files given")(
      "runs", po::value(&runs)->multitoken(), "results files of one configuration (positional)")(
      "final", po::value(&final_table), "instead: the final-value table of every configuration under RESULTS/runs")(
      "seeds-out", po::value(&seeds_out), "with --final: the final values of every run, one row each")(
      "latex", po::value(&latex_out), "with --final: the table as a LaTeX fragment (paper/; the sweep left out)")(
      "results", po::value(&results)->default_value("results"), "with --final: the results folder")(
      "compare", po::value<std::vector<std::string>>()->multitoken(),
      "instead: X_DIR Y_DIR, two configurations' folders of seedK.csv compared on their final values");
  po::positional_options_description positional;
  positional.add("runs", -1);
  po::variables_map vm;
  if (!parse_command_line(argc, argv, options, vm, positional)) return 0;
  if (vm.count("compare")) {
    const auto dirs = vm["compare"].as<std::vector<std::string>>();
    if (dirs.size() != 2) throw std::invalid_argument("--compare takes two folders, X_DIR Y_DIR");
    print_comparison(dirs[0], dirs[1]);
    return 0;
  }
  if (!final_table.empty()) {
    if (!out.empty() || !runs.empty()) throw std::invalid_argument("--final reads every stored run itself: give no --out or runs");
    check_output_path("--final", final_table, {});
    if (!seeds_out.empty()) check_output_path("--seeds-out", seeds_out, {});
    if (!latex_out.empty()) check_output_path("--latex", latex_out, {});
    write_final_tables(results, final_table, seeds_out, latex_out);
    return 0;
  }
  if (out.empty()) throw std::invalid_argument("the option '--out' is required (or --final)");
  check_output_path("--out", out, runs);  // before reading: `--out a.csv a.csv b.csv` would destroy run a
  std::vector<ResultsTable> tables;
  for (const auto& path : runs) tables.push_back(read_results(path));
  write_results(mean_over_runs(tables), out);
  if (!tables.empty()) print_final_values(directory_name(runs.front()), tables);
  return 0;
}

}  // namespace micarl
