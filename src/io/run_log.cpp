#include "io/run_log.hpp"

#include "io/provenance.hpp"
#include "common/input_checks.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace micarl {

namespace {

std::string duration(double seconds) {
  char buf[32];
  long s = std::lround(seconds);
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, s / 60 % 60);
  else if (s >= 60)
    std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%lds", s);
  return buf;
}

}  // namespace

std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma - start));
    if (comma == std::string::npos) return fields;
    start = comma + 1;
  }
}

std::string csv_number(double x) {
  if (std::isnan(x)) return "nan";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

std::string RunLog::header(RunSchema schema, bool with_eval_end) {
  std::string columns = "iteration,steps,reward,eval_reward,loss,entropy,kl,hidden,seconds";
  if (schema == RunSchema::baseline) columns += ",loss_last,entropy_last,kl_last";
  return with_eval_end ? columns + ",eval_end" : columns;
}

RunLog::RunLog(std::string path, std::string label, long total_rows, bool quiet, std::function<double(long)> row_cost,
               RunSchema schema)
    : path_(std::move(path)), label_(std::move(label)), total_rows_(total_rows), quiet_(quiet), schema_(schema),
      row_cost_(row_cost ? std::move(row_cost) : [](long) { return 1.0; }), start_(std::chrono::steady_clock::now()) {
  if (path_.empty()) return;
  file_ = std::make_unique<OutputFile>(path_);
  file_->write(header(schema_) + "\n");
}

RunLog::~RunLog() = default;  // an unfinished run removes its temporary; FILE stays as it was

double RunLog::elapsed_seconds() const {
  return seconds_before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void RunLog::save(CheckpointWriter& out) const {
  out.put_string(written_);
  out.put_value<std::int64_t>(rows_);
  out.put_value(elapsed_seconds());
}

namespace {

// The largest wall time a checkpoint may state: ten years. (A run that long cannot be finished by
// any limit of the trainer; 1e300 or NaN would write a 60-character or `nan` seconds column.)
constexpr double kLargestSavedSeconds = 10 * 365.25 * 86400;

// A decimal integer exactly as std::to_string writes it (no sign, no leading zero, no space).
bool canonical_integer(const std::string& text, long& value) {
  if (text.empty() || text.size() > 18 || text.find_first_not_of("0123456789") != std::string::npos) return false;
  if (text.size() > 1 && text[0] == '0') return false;
  value = std::stol(text);
  return true;
}

// A number exactly as csv_number writes it: finite, or "nan".
bool canonical_number(const std::string& text, double& value) {
  if (text == "nan") return value = kNotApplicable, true;
  if (text.empty() || text.find_first_not_of("0123456789+-.e") != std::string::npos) return false;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(value) && csv_number(value) == text;
}

}  // namespace

void RunLog::check_saved_rows(const CheckpointReader& in) const {
  if (rows_ < 0 || rows_ > total_rows_) in.fail("a row count out of range (" + std::to_string(rows_) + ")");
  if (!std::isfinite(seconds_before_) || seconds_before_ < 0 || seconds_before_ > kLargestSavedSeconds)
    in.fail("an elapsed time that is not a finite number of seconds from 0 to 10 years");
  const auto columns = csv_fields(header(schema_)), names = columns;
  const std::size_t seconds_column = 8;  // iteration,steps,reward,eval_reward,loss,entropy,kl,hidden,seconds
  long row = 0, previous_steps = 0;
  double previous_seconds = 0;
  std::size_t start = 0;
  while (start < written_.size()) {
    const std::size_t end = written_.find('\n', start);
    if (end == std::string::npos) in.fail("a saved row without its newline");
    const std::string line = written_.substr(start, end - start);
    start = end + 1;
    ++row;
    const std::string where = "saved row " + std::to_string(row);
    const auto fields = csv_fields(line);
    if (fields.size() != columns.size()) in.fail(where + " has " + std::to_string(fields.size()) + " fields, not " +
                                                 std::to_string(columns.size()));
    long iteration = 0, steps = 0, hidden = 0;
    if (!canonical_integer(fields[0], iteration) || iteration != row) in.fail(where + ": iteration is not " + std::to_string(row));
    if (!canonical_integer(fields[1], steps) || steps <= previous_steps) in.fail(where + ": steps do not increase");
    if (!canonical_integer(fields[7], hidden)) in.fail(where + ": hidden is not a count");
    for (std::size_t k = 2; k < fields.size(); ++k) {
      if (k == 7) continue;
      double x = 0;
      if (k == seconds_column) {
        char* stop = nullptr;
        x = std::strtod(fields[k].c_str(), &stop);
        char canonical[64];
        std::snprintf(canonical, sizeof canonical, "%.3f", x);
        if (stop != fields[k].c_str() + fields[k].size() || !std::isfinite(x) || x < previous_seconds ||
            x > seconds_before_ + 0.001 || fields[k] != canonical)
          in.fail(where + ": seconds '" + printable(fields[k]) + "' are not a time from the previous row's to the saved elapsed time");
        previous_seconds = x;
      } else if (!canonical_number(fields[k], x) || (names[k] == "loss" && std::isnan(x))) {
        in.fail(where + ": " + names[k] + " '" + printable(fields[k]) + "' is not a finite number as the trainer writes it");
      }
    }
    previous_steps = steps;
  }
  if (row != rows_) in.fail(std::to_string(row) + " saved rows, the checkpoint states " + std::to_string(rows_));
  last_steps_ = previous_steps;
}

void RunLog::resume(CheckpointReader& in) {
  written_ = in.get_string();
  rows_ = static_cast<long>(in.get_value<std::int64_t>());
  seconds_before_ = in.get_value<double>();
  check_saved_rows(in);  // before anything is written: a damaged row never reaches the result
  resumed_ = true;
  start_ = std::chrono::steady_clock::now();
  if (file_) {
    file_->write(written_);
    file_->flush();
  }
  if (!quiet_)
    std::fprintf(stderr, "[%s] resumed from its checkpoint after row %ld of %ld\n", label_.c_str(), rows_, total_rows_);
}

void RunLog::check_resumed_state(const CheckpointReader& in, long rows, long steps) const {
  if (rows != rows_ || steps != last_steps_)
    in.fail("the algorithm's state (row " + std::to_string(rows) + ", step " + std::to_string(steps) +
            ") is not that of the saved rows (row " + std::to_string(rows_) + ", step " + std::to_string(last_steps_) + ")");
}

double RunLog::eta_seconds(double elapsed, long rows_done, long total_rows, const std::function<double(long)>& row_cost) {
  double done = 0, left = 0;  // work of the rows so far and of the rows to come
  for (long k = 1; k <= total_rows; ++k) (k <= rows_done ? done : left) += row_cost(k);
  return done > 0 ? elapsed * left / done : 0;
}

void RunLog::add(const RunRow& row) {
  const double seconds = elapsed_seconds();
  // A diverging run stops here: a NaN or Inf loss, or an infinite figure. (NaN elsewhere means
  // "not applicable": entropy and kl for DQN, the _last columns for MicaRL, reward before any
  // episode has completed.)
  if (!std::isfinite(row.loss) || std::isinf(row.reward) || std::isinf(row.eval_reward) ||
      std::isinf(row.entropy) || std::isinf(row.kl) || std::isinf(row.loss_last) || std::isinf(row.entropy_last) ||
      std::isinf(row.kl_last) || std::isinf(row.eval_end))
    throw Divergence(label_ + ": diverged at row " + std::to_string(row.iteration) + " (loss " +
                     std::to_string(row.loss) + ", reward " + std::to_string(row.reward) + ")");
  if (file_) {
    std::string line = std::to_string(row.iteration) + "," + std::to_string(row.steps) + ",";
    for (double x : {row.reward, row.eval_reward, row.loss, row.entropy, row.kl}) line += csv_number(x) + ",";
    char tail[64];
    std::snprintf(tail, sizeof tail, "%ld,%.3f", row.hidden, seconds);
    line += tail;
    if (schema_ == RunSchema::baseline)
      for (double x : {row.loss_last, row.entropy_last, row.kl_last}) line += "," + csv_number(x);
    line += "," + csv_number(row.eval_end) + "\n";
    file_->write(line);
    file_->flush();
    written_ += line;
  }
  ++rows_;
  if (!quiet_) {
    const double eta = eta_seconds(seconds, row.iteration, total_rows_, row_cost_);
    std::fprintf(stderr, "[%s] %ld/%ld steps %ld reward %.2f eval %.2f end %.2f loss %.4g %.1fs ETA %s\n",
                 label_.c_str(), row.iteration, total_rows_, row.steps, row.reward, row.eval_reward, row.eval_end,
                 row.loss, seconds, duration(eta).c_str());
  }
}

void RunLog::finish() {
  if (!file_) return;
  // RESULT.provenance is written to its temporary and synced first, but renamed into place only
  // after the result's own rename succeeded: a failed rename leaves both the old result and its
  // old provenance exactly as they were.
  OutputFile provenance(provenance_path(path_));
  provenance.write(provenance_text(elapsed_seconds(), resumed_));
  provenance.prepare();
  file_->commit();  // on failure the provenance's temporary is removed as `provenance` unwinds
  file_.reset();
  try {
    provenance.commit();
  } catch (const OutputError&) {
    // The old provenance would describe another result: none is better than a false one.
    ::unlink(provenance.path().c_str());
    throw;
  }
}

}  // namespace micarl
