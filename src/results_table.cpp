#include "results_table.hpp"

#include "seed_statistics.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "input_checks.hpp"
#include "output_file.hpp"
#include "run_log.hpp"

namespace micarl {

namespace {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream ss(line);
  std::string field;
  while (std::getline(ss, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

[[noreturn]] void fail(const std::string& path, long line, const std::string& what) {
  throw ResultsFileError(path + ":" + std::to_string(line) + ": " + what);
}

}  // namespace

int ResultsTable::column(const std::string& name) const {
  for (size_t k = 0; k < columns.size(); ++k)
    if (columns[k] == name) return static_cast<int>(k);
  throw ResultsFileError(path + ": no column '" + name + "'");
}

std::vector<double> ResultsTable::values(const std::string& name) const {
  const int k = column(name);
  std::vector<double> out;
  for (const auto& row : rows) out.push_back(row[k]);
  return out;
}

// A stored number: "nan" (not applicable) or a finite decimal number, nothing around it.
bool parse_number(const std::string& f, double& x) {
  if (f == "nan") {
    x = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (f.empty() || f.find_first_not_of("0123456789+-.eE") != std::string::npos) return false;
  char* end = nullptr;
  errno = 0;
  x = std::strtod(f.c_str(), &end);
  return *end == '\0' && errno != ERANGE && std::isfinite(x);
}

ResultsTable read_results(const std::string& path) {
  struct stat info;
  if (::stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode)) throw ResultsFileError(path + ": is a directory");
  std::ifstream in(path);
  if (!in) throw ResultsFileError(path + ": cannot read: " + std::strerror(errno));
  ResultsTable table;
  table.path = path;
  std::string line;
  long number = 0;
  if (!std::getline(in, line)) fail(path, 1, "empty file (expected the header)");
  ++number;
  if (in.eof()) fail(path, number, "the header has no final newline: the file is cut short");
  table.columns = split_csv_line(line);
  for (const auto& name : table.columns)
    if (name.empty() || name.find_first_not_of("abcdefghijklmnopqrstuvwxyz_") != std::string::npos)
      fail(path, number, "bad column name '" + printable(name) + "' in the header");
  while (std::getline(in, line)) {
    ++number;
    // A run is written row by row: a last line without its newline is a run cut short.
    if (in.eof()) fail(path, number, "the last line has no final newline: the file is cut short");
    const auto fields = split_csv_line(line);
    if (fields.size() != table.columns.size())
      fail(path, number, std::to_string(fields.size()) + " fields, the header has " + std::to_string(table.columns.size()));
    std::vector<double> row;
    for (size_t k = 0; k < fields.size(); ++k) {
      double x;
      if (!parse_number(fields[k], x))
        fail(path, number, "column '" + table.columns[k] + "': '" + printable(fields[k]) + "' is not a finite number");
      row.push_back(x);
    }
    table.rows.push_back(std::move(row));
  }
  if (in.bad()) fail(path, number, std::string("read error: ") + std::strerror(errno));
  if (table.rows.empty()) fail(path, number, "no rows");
  table.column("steps");
  return table;
}

ResultsTable mean_over_runs(const std::vector<ResultsTable>& runs) {
  if (runs.empty()) throw ResultsFileError("no results files to average");
  const ResultsTable& first = runs.front();
  for (const auto& run : runs) {
    if (run.columns != first.columns) throw ResultsFileError(run.path + ": columns differ from " + first.path);
    if (run.rows.size() != first.rows.size())
      throw ResultsFileError(run.path + ": " + std::to_string(run.rows.size()) + " rows, " + first.path + " has " +
                             std::to_string(first.rows.size()));
    if (run.values("steps") != first.values("steps")) throw ResultsFileError(run.path + ": steps differ from " + first.path);
  }
  ResultsTable out;
  out.path = "mean of " + std::to_string(runs.size()) + " runs";
  const int iteration = first.column("iteration"), steps = first.column("steps");
  out.columns = {"iteration", "steps"};
  std::vector<int> measured;
  for (size_t k = 0; k < first.columns.size(); ++k) {
    if (static_cast<int>(k) == iteration || static_cast<int>(k) == steps) continue;
    measured.push_back(static_cast<int>(k));
    out.columns.push_back(first.columns[k] + "_mean");
    out.columns.push_back(first.columns[k] + "_std");
    out.columns.push_back(first.columns[k] + "_ci_low");
    out.columns.push_back(first.columns[k] + "_ci_high");
  }
  out.columns.push_back("runs");
  for (size_t r = 0; r < first.rows.size(); ++r) {
    std::vector<double> row = {first.rows[r][iteration], first.rows[r][steps]};
    for (int k : measured) {
      // Mean and (population) standard deviation over the runs where the figure exists.
      double sum = 0, sum2 = 0;
      int count = 0;
      for (const auto& run : runs) {
        const double x = run.rows[r][k];
        if (std::isnan(x)) continue;
        sum += x;
        ++count;
      }
      const double mean = count ? sum / count : NAN;
      for (const auto& run : runs)
        if (!std::isnan(run.rows[r][k])) sum2 += (run.rows[r][k] - mean) * (run.rows[r][k] - mean);
      row.push_back(mean);
      row.push_back(count ? std::sqrt(sum2 / count) : NAN);
      // The 95% bootstrap interval of that mean (src/seed_statistics.hpp); NaN below two runs.
      std::vector<double> present;
      for (const auto& run : runs)
        if (!std::isnan(run.rows[r][k])) present.push_back(run.rows[r][k]);
      const Interval ci = present.size() >= 2 ? bootstrap_mean_interval(present) : Interval{NAN, NAN};
      row.push_back(ci.low);
      row.push_back(ci.high);
    }
    row.push_back(static_cast<double>(runs.size()));
    out.rows.push_back(std::move(row));
  }
  return out;
}

void write_results(const ResultsTable& table, const std::string& path) {
  std::string text;
  for (size_t k = 0; k < table.columns.size(); ++k) text += (k ? "," : "") + table.columns[k];
  text += "\n";
  for (const auto& row : table.rows) {
    for (size_t k = 0; k < row.size(); ++k) text += (k ? "," : "") + csv_number(row[k]);
    text += "\n";
  }
  write_file_atomically(path, text);
}

double window_mean(const ResultsTable& run, const std::string& column, long first, long last) {
  const auto v = run.values(column);
  const long n = static_cast<long>(v.size());
  if (first < 0) first += n;
  if (last <= 0) last += n;
  first = std::max(0L, first);
  last = std::min(n, last);
  double sum = 0;
  long count = 0;
  for (long k = first; k < last; ++k)
    if (!std::isnan(v[k])) sum += v[k], ++count;
  return count ? sum / count : NAN;
}

double final_value(const ResultsTable& run, const std::string& column) { return window_mean(run, column, -kFinalRows, 0); }

}  // namespace micarl
