#include "results/results_table.hpp"

#include "results/seed_statistics.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <set>
#include <sstream>
#include <utility>

#include "common/input_checks.hpp"
#include "io/output_file.hpp"
#include "io/provenance.hpp"
#include "io/run_log.hpp"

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

std::string joined(const std::vector<std::string>& columns) {
  std::string text;
  for (size_t k = 0; k < columns.size(); ++k) text += (k ? "," : "") + columns[k];
  return text;
}

// The headers a file of this kind may have, each with what it is.
std::vector<std::pair<std::string, std::string>> accepted_headers(ResultsKind kind) {
  std::vector<std::pair<std::string, std::string>> out;
  for (bool with_eval_end : {true, false})
    for (auto [schema, what] : {std::pair<RunSchema, const char*>{RunSchema::micarl, "MicaRL's (and the oldest baselines')"},
                                {RunSchema::baseline, "the baselines'"}}) {
      std::vector<std::string> columns = split_csv_line(RunLog::header(schema, with_eval_end));
      if (kind == ResultsKind::mean) columns = mean_columns(columns);
      out.emplace_back(joined(columns), std::string(what) + (with_eval_end ? "" : " without eval_end"));
    }
  return out;
}

// Refuses a header that is not one of `kind`'s, naming those that are.
void check_header(const std::string& path, const std::string& header, ResultsKind kind) {
  if (kind == ResultsKind::any) return;
  std::string expected;
  for (const auto& [accepted, what] : accepted_headers(kind)) {
    if (header == accepted) return;
    expected += std::string(expected.empty() ? "" : " or ") + what + " '" + accepted + "'";
  }
  fail(path, 1, std::string("not the header of a ") + (kind == ResultsKind::mean ? "mean over runs" : "run") + ": '" +
                    printable(header) + "' (expected " + expected + ")");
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

ResultsTable read_results(const std::string& path, ResultsKind kind) {
  struct stat info;
  if (::stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode)) throw ResultsFileError(path + ": is a directory");
  // Read whole first: a FIFO or device (/dev/zero) is refused before it is opened for reading,
  // and no results file is larger than kResultsFileLimit.
  std::istringstream in;
  try {
    in.str(read_input_file(path, kResultsFileLimit));
  } catch (const InputFileError& e) {
    if (e.error) throw ResultsFileError(path + ": cannot read: " + std::strerror(e.error));
    throw ResultsFileError(e.what());
  }
  ResultsTable table;
  table.path = path;
  std::string line;
  long number = 0;
  // The authors' files end their lines with CR LF (RFC 4180); ours, and so every run, with LF.
  const auto end_of_line = [&] {
    if (kind == ResultsKind::any && !line.empty() && line.back() == '\r') line.pop_back();
  };
  if (!std::getline(in, line)) fail(path, 1, "empty file (expected the header)");
  end_of_line();
  ++number;
  if (in.eof()) fail(path, number, "the header has no final newline: the file is cut short");
  table.columns = split_csv_line(line);
  for (const auto& name : table.columns)
    if (name.empty() || name.find_first_not_of(kind == ResultsKind::any ? "abcdefghijklmnopqrstuvwxyz_ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789"
                                                                         : "abcdefghijklmnopqrstuvwxyz_") != std::string::npos)
      fail(path, number, "bad column name '" + printable(name) + "' in the header");
  check_header(path, line, kind);
  while (std::getline(in, line)) {
    end_of_line();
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
  return table;
}

std::vector<std::string> mean_columns(const std::vector<std::string>& run_columns) {
  std::vector<std::string> out = {"iteration", "steps"};
  for (const auto& name : run_columns) {
    if (name == "iteration" || name == "steps") continue;
    for (const char* statistic : {"_mean", "_std", "_ci_low", "_ci_high"}) out.push_back(name + statistic);
  }
  out.push_back("runs");
  return out;
}

ResultsTable mean_over_runs(const std::vector<ResultsTable>& runs) {
  if (runs.empty()) throw ResultsFileError("no results files to average");
  const ResultsTable& first = runs.front();
  // The columns averaged: the first run's, less `eval_end` when some run was stored before that
  // column existed (the runs are then averaged over the columns they share, in the same order).
  auto without_eval_end = [](std::vector<std::string> columns) {
    if (!columns.empty() && columns.back() == "eval_end") columns.pop_back();
    return columns;
  };
  std::vector<std::string> columns = first.columns;
  for (const auto& run : runs)
    if (run.columns.empty() || run.columns.back() != "eval_end") columns = without_eval_end(columns);
  for (const auto& run : runs) {
    // A baseline run written before the _last columns cannot be averaged with a newer one.
    if (run.columns != columns && without_eval_end(run.columns) != columns)
      throw ResultsFileError(run.path + ": its columns '" + joined(run.columns) + "' differ from those of " + first.path +
                             " '" + joined(first.columns) + "': runs with other columns cannot be averaged (run the "
                             "older ones again)");
    if (run.rows.size() != first.rows.size())
      throw ResultsFileError(run.path + ": " + std::to_string(run.rows.size()) + " rows, " + first.path + " has " +
                             std::to_string(first.rows.size()));
    if (run.values("steps") != first.values("steps")) throw ResultsFileError(run.path + ": steps differ from " + first.path);
  }
  ResultsTable out;
  out.path = "mean of " + std::to_string(runs.size()) + " runs";
  const int iteration = first.column("iteration"), steps = first.column("steps");
  out.columns = mean_columns(columns);
  std::vector<int> measured;  // in the order of mean_columns(); the same index in every run
  for (size_t k = 0; k < columns.size(); ++k)
    if (static_cast<int>(k) != iteration && static_cast<int>(k) != steps) measured.push_back(static_cast<int>(k));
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
      // The 95% Student-t interval of that mean (src/results/seed_statistics.hpp: it covers at five
      // seeds, where the percentile bootstrap does not); NaN below two runs.
      std::vector<double> present;
      for (const auto& run : runs)
        if (!std::isnan(run.rows[r][k])) present.push_back(run.rows[r][k]);
      const Interval ci = present.size() >= 2 ? t_interval(present) : Interval{NAN, NAN};
      row.push_back(ci.low);
      row.push_back(ci.high);
    }
    row.push_back(static_cast<double>(runs.size()));
    out.rows.push_back(std::move(row));
  }
  return out;
}

void write_results(const ResultsTable& table, const std::string& path) {
  std::string text = joined(table.columns) + "\n";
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

bool has_column(const ResultsTable& run, const std::string& name) {
  return std::find(run.columns.begin(), run.columns.end(), name) != run.columns.end();
}

long first_row_above(const std::vector<double>& values, double line) {
  const auto first = std::find_if(values.begin(), values.end(), [line](double x) { return x > line; });
  return first == values.end() ? 0 : static_cast<long>(first - values.begin()) + 1;
}
long first_row_above(const ResultsTable& run, const std::string& column, double line) {
  return first_row_above(run.values(column), line);
}

namespace {
// The seedK.EXTENSION files directly in DIR, as (K, path), in seed order.
std::vector<std::pair<int, std::string>> seed_files_with(const std::string& dir, const std::string& extension) {
  const std::regex seed_file("seed([0-9]+)\\" + extension);
  std::vector<std::pair<int, std::string>> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    std::smatch m;
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && std::regex_match(name, m, seed_file)) files.emplace_back(std::stoi(m[1]), entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}
}  // namespace

std::vector<std::pair<int, std::string>> seed_files_in(const std::string& dir) { return seed_files_with(dir, ".csv"); }

std::vector<double> RunInProgress::column(const std::string& name) const {
  std::vector<double> values;
  const auto it = progress.find(name);
  if (it == progress.end()) return values;
  std::istringstream words(it->second);
  for (std::string word; words >> word;) {
    char* end = nullptr;
    const double x = std::strtod(word.c_str(), &end);
    values.push_back(*end == '\0' ? x : std::numeric_limits<double>::quiet_NaN());
  }
  return values;
}

std::vector<RunInProgress> runs_in_progress(const std::string& dir) {
  std::vector<RunInProgress> runs;
  if (!std::filesystem::is_directory(dir)) return runs;
  // A run is in progress where its checkpoint or its progress file is and its CSV is not: the
  // checkpoints stay on the machine that runs them (never committed), so a clone finds the same
  // runs, with the same rows so far, from the progress files alone.
  std::set<int> seeds;
  for (const auto& [seed, path] : seed_files_with(dir, ".checkpoint")) seeds.insert(seed);
  for (const auto& [seed, path] : seed_files_with(dir, ".progress")) seeds.insert(seed);
  for (const auto& [seed, path] : seed_files_in(dir)) seeds.erase(seed);
  for (const int seed : seeds) {
    RunInProgress run{seed, {}};
    const std::string progress = dir + "/seed" + std::to_string(seed) + ".progress";
    if (std::filesystem::is_regular_file(progress)) {
      run.progress = read_provenance(progress);
      const auto reached = run.progress.find("iterations_reached");
      if (reached == run.progress.end() || run.column("reward").size() != std::strtoul(reached->second.c_str(), nullptr, 10))
        throw ResultsFileError(progress + ": its reward list does not have iterations_reached numbers");
    }
    runs.push_back(std::move(run));
  }
  return runs;
}

std::map<std::string, std::vector<std::pair<int, std::string>>> stored_configurations(const std::string& runs_dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(runs_dir)) throw std::invalid_argument("--results: no directory " + runs_dir);
  std::map<std::string, std::vector<std::pair<int, std::string>>> found;
  for (const auto& entry : fs::recursive_directory_iterator(runs_dir))
    if (entry.is_directory()) {
      auto files = seed_files_in(entry.path().string());
      if (!files.empty()) found[fs::relative(entry.path(), runs_dir).generic_string()] = std::move(files);
    }
  return found;
}

std::optional<double> wall_seconds(const std::map<std::string, std::string>& provenance, const std::string& path) {
  const auto wall = provenance.find("wall_seconds");
  if (wall == provenance.end()) return std::nullopt;
  const std::string& text = wall->second;
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(x) || x < 0)
    throw ResultsFileError(path + ": wall_seconds '" + text + "' is not a number of seconds");
  return x;
}


}  // namespace micarl
