// Reading stored results files back: a strict CSV reader for the RunLog schemas (MicaRL's and
// the baselines'), and the mean and standard deviation over seeds that the figures draw.
#pragma once
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace micarl {

// A malformed results file: the message names the file and the line.
struct ResultsFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The wall_seconds of a provenance file (its key = value lines, io/provenance.hpp) read from PATH,
// or nothing when it gives none; ResultsFileError when it is not a number of seconds.
std::optional<double> wall_seconds(const std::map<std::string, std::string>& provenance, const std::string& path);

// One results file: its column names and a row of numbers per line (NaN where "nan").
struct ResultsTable {
  std::string path;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;

  int column(const std::string& name) const;  // throws ResultsFileError if absent
  std::vector<double> values(const std::string& name) const;
};

// What a file holds: one run, with one of RunLog's headers (RunSchema: MicaRL's nine columns,
// which the oldest baselines' files have too, or the baselines' twelve), or a
// mean over runs, with the mean_columns() of one of those.
// `any`: a plain CSV of numbers under any header of names (the authors' anchors, results/anchors).
enum class ResultsKind { run, mean, any };

// Reads FILE; throws ResultsFileError("FILE:LINE: ...") for a missing file, a header that is
// not one of `kind`'s, a wrong column count or a field that is not a number.
ResultsTable read_results(const std::string& path, ResultsKind kind = ResultsKind::run);

// The columns of the mean of runs with these columns: iteration, steps, then for each measured
// column (every other one) NAME_mean, NAME_std (population standard deviation) and NAME_ci_low,
// NAME_ci_high (95% Student-t interval of the mean over the runs, NaN with fewer than two), and
// runs.
std::vector<std::string> mean_columns(const std::vector<std::string>& run_columns);

// Seeds of one configuration: every file must have the same columns and the same steps column.
// The result has the mean_columns() of theirs.
ResultsTable mean_over_runs(const std::vector<ResultsTable>& runs);

void write_results(const ResultsTable& table, const std::string& path);  // atomic, like RunLog

// Mean of COLUMN over rows [first, last) of one run (negative: counted from the end), rows where
// it is NaN skipped (NaN if all are).
double window_mean(const ResultsTable& run, const std::string& column, long first, long last);
// A run's final value of COLUMN: the mean of its last 10 rows (the last 100 000 steps).
constexpr long kFinalRows = 10;
double final_value(const ResultsTable& run, const std::string& column);
// Whether RUN has the column NAME (a run stored before a column existed lacks it: eval_end).
bool has_column(const ResultsTable& run, const std::string& name);

// MountainCar: a run learns when its reward is above this line (-200 is every step's -1 for the
// 200 steps of an episode that never reaches the flag).
constexpr double kMountainCarLearnsAbove = -190;
// The first row (1-based) whose COLUMN is above LINE, 0 when none (of a column's VALUES: the first
// of them above LINE).
long first_row_above(const ResultsTable& run, const std::string& column, double line);
long first_row_above(const std::vector<double>& values, double line);

// The seedK.csv files directly in DIR, as (K, path), in seed order.
std::vector<std::pair<int, std::string>> seed_files_in(const std::string& dir);
// The runs in progress in DIR (none if DIR is none), in seed order: each seed K with a
// seedK.checkpoint or a seedK.progress file and no seedK.csv (a clone has the progress files, not
// the checkpoints, which are never committed), each with what its writer keeps beside the
// checkpoint, if it does (the authors' harness: seedK.progress, key = value lines: its settings,
// iterations_reached, and each logged column so far as a list of numbers). A malformed progress
// file is a ResultsFileError naming it.
struct RunInProgress {
  int seed = 0;
  std::map<std::string, std::string> progress;  // empty: none kept
  std::vector<double> column(const std::string& name) const;  // a logged column so far; none: empty
};
std::vector<RunInProgress> runs_in_progress(const std::string& dir);
// Every configuration under RUNS_DIR: a directory holding seedK.csv files (the sweep's are one
// level deeper), named by its path below RUNS_DIR, with its runs in seed order. Throws
// std::invalid_argument when RUNS_DIR is not a directory.
std::map<std::string, std::vector<std::pair<int, std::string>>> stored_configurations(const std::string& runs_dir);

}  // namespace micarl
