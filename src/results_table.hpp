// Reading stored results files back: a strict CSV reader for the RunLog schema, and the
// mean and standard deviation over seeds that the figures draw.
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

namespace micarl {

// A malformed results file: the message names the file and the line.
struct ResultsFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One results file: its column names and a row of numbers per line (NaN where "nan").
struct ResultsTable {
  std::string path;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;

  int column(const std::string& name) const;  // throws ResultsFileError if absent
  std::vector<double> values(const std::string& name) const;
};

// Reads FILE; throws ResultsFileError("FILE:LINE: ...") for a missing file, a header that is
// not RunLog's, a wrong column count or a field that is not a number.
ResultsTable read_results(const std::string& path);

// Seeds of one configuration: every file must have the same steps column. Output columns are
// iteration, steps, then NAME_mean and NAME_std for each measured column, and runs.
ResultsTable mean_over_runs(const std::vector<ResultsTable>& runs);

void write_results(const ResultsTable& table, const std::string& path);  // atomic, like RunLog

}  // namespace micarl
