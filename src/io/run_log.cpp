#include "io/run_log.hpp"

#include "io/provenance.hpp"

#include <cmath>
#include <cstdio>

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

void RunLog::resume(CheckpointReader& in) {
  written_ = in.get_string();
  rows_ = static_cast<long>(in.get_value<std::int64_t>());
  seconds_before_ = in.get_value<double>();
  resumed_ = true;
  start_ = std::chrono::steady_clock::now();
  if (file_) {
    file_->write(written_);
    file_->flush();
  }
  if (!quiet_)
    std::fprintf(stderr, "[%s] resumed from its checkpoint after row %ld of %ld\n", label_.c_str(), rows_, total_rows_);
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
  // RESULT.provenance first: a results file under its final name always has its provenance.
  const std::string provenance_file = provenance_path(path_);
  OutputFile provenance(provenance_file);
  provenance.write(provenance_text(elapsed_seconds(), resumed_));
  provenance.commit();
  try {
    file_->commit();
  } catch (const OutputError&) {
    std::remove(provenance_file.c_str());  // it would describe a result that was not stored
    throw;
  }
  file_.reset();
}

}  // namespace micarl
