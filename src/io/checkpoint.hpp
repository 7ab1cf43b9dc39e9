// Checkpoints: a killed run loses at most one iteration (MicaRL) or one row (DQN, A2C).
//
// After each row a run writes FILE.checkpoint (atomically, beside its temporary) holding
// everything the rest of the run depends on: the rows so far, the networks, the optimizer state
// that persists across rows, every random stream, every environment copy's state, the episode
// returns and whatever collection has pending. A run started with the same command and --out
// finds it, restores it and goes on, ending with exactly the bytes an uninterrupted run writes
// (the seconds column aside). The checkpoint is tagged with a hash of the binary's bytes and
// the run's full effective settings: one from another binary or another command is refused
// (exit 2) with the first difference, never used. It is removed when the run completes.
//
// The format: a magic line, the payload's length (8 bytes) and its SHA-256 (32 bytes), then the
// payload: the two tags, the raw bytes of the values in the order the algorithm saves them, and
// an end marker. Before anything of it is read, the file must be a regular file no larger than the
// machine's memory, its length must be the stated one and the checksum must match: a checkpoint
// with any byte damaged, cut short or edited is refused (exit 2, "checkpoint FILE is damaged
// (...): remove it to start the run over"), never resumed. Then every length is checked against the
// bytes that remain before anything is allocated, every shape against the run's settings, and the
// saved rows are parsed back (src/io/run_log.cpp: finite numbers, iterations in order, steps
// consistent with the algorithm's state, seconds finite and sane) before they are copied.
#pragma once
#include <Eigen/Core>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "common/algorithms.hpp"
#include "environment.hpp"
#include "common/rng.hpp"

namespace micarl {

// A checkpoint that cannot be used: another binary or command, or a damaged file (exit 2).
struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The run's full effective settings, one "name=value" line per option of the command line and
// config file together (what does not change the results is left out: --out, --quiet, --config,
// --stop-with-parent).
std::string run_settings(const po::variables_map& vm, const RunSpec& spec);

class CheckpointWriter {
 public:
  template <class T>
  void put_value(const T& x) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&x), sizeof x);
  }
  void put_string(const std::string& s) {
    put_value<std::uint64_t>(s.size());
    bytes_ += s;
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put_value<std::uint64_t>(v.size());
    bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  // An Eigen matrix, vector or array: rows, columns, then the coefficients.
  template <class M>
  void put_matrix(const M& m) {
    put_value<std::int64_t>(m.rows());
    put_value<std::int64_t>(m.cols());
    bytes_.append(reinterpret_cast<const char*>(m.data()), m.size() * sizeof(typename M::Scalar));
  }
  void put_rng(const Rng& rng) { put_value(rng.state()); }
  // The internal state and the step counter of the time limit.
  void put_environment(const Environment& env);

  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class CheckpointReader {
 public:
  CheckpointReader(std::string path, std::string bytes, std::size_t offset)
      : path_(std::move(path)), bytes_(std::move(bytes)), offset_(offset) {}

  template <class T>
  T get_value() {
    static_assert(std::is_trivially_copyable_v<T>);
    T x;
    std::memcpy(&x, take(sizeof x), sizeof x);
    return x;
  }
  std::string get_string() {
    const auto n = get_value<std::uint64_t>();
    const char* data = take(n);  // bounded by the bytes that remain, before any allocation
    return std::string(data, n);
  }
  // Every length is checked against the bytes that remain before the vector is allocated.
  template <class T>
  std::vector<T> get_vector() {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto n = get_value<std::uint64_t>();
    if (n > remaining() / sizeof(T)) fail("a vector longer than the rest of the file");
    const char* data = take(n * sizeof(T));
    std::vector<T> v(n);
    if (n) std::memcpy(v.data(), data, n * sizeof(T));
    return v;
  }
  template <class M>
  void get_matrix(M& m) {
    const auto rows = get_value<std::int64_t>(), cols = get_value<std::int64_t>();
    if (rows < 0 || cols < 0 || (M::ColsAtCompileTime == 1 && cols != 1)) fail("a matrix of impossible shape");
    const std::uint64_t scalars = remaining() / sizeof(typename M::Scalar);
    if ((rows && static_cast<std::uint64_t>(cols) > scalars / static_cast<std::uint64_t>(rows)) ||
        static_cast<std::uint64_t>(rows) > scalars)
      fail("a matrix larger than the rest of the file");
    const std::size_t size = static_cast<std::size_t>(rows * cols) * sizeof(typename M::Scalar);
    const char* data = take(size);
    m.resize(rows, cols);
    if (size) std::memcpy(m.data(), data, size);
  }
  // Checks that the matrix just read has the shape the run's settings imply.
  template <class M>
  void get_matrix(M& m, Eigen::Index rows, Eigen::Index cols) {
    get_matrix(m);
    if (m.rows() != rows || m.cols() != cols) fail("a matrix of the wrong shape");
  }
  void get_rng(Rng& rng) { rng.set_state(get_value<std::array<std::uint64_t, 4>>()); }
  void get_environment(Environment& env);

  // The end marker: everything was read and nothing is missing.
  void expect_end();
  [[noreturn]] void fail(const std::string& what) const;
  std::size_t remaining() const { return bytes_.size() - offset_; }
  const std::string& path() const { return path_; }

 private:
  const char* take(std::size_t n);

  std::string path_, bytes_;
  std::size_t offset_;
};

// A diverged run is over: its checkpoint would only diverge again at the same row, so it is
// removed (under the result's lock; left alone if another run holds it). A run that failed for
// another reason (a full disk) keeps it: once the cause is gone, the same command resumes.
void discard_checkpoint(const std::string& result);

// The checkpoint of one run's results file.
class RunCheckpoint {
 public:
  // `result` is the run's --out (empty: no checkpoint); `settings` from run_settings(). Call
  // with the result's WriterLock held (the RunLog): it removes killed writers' temporaries.
  // `restart_stale`: a checkpoint of another build is ignored (a message on stderr; the run
  // starts over and overwrites it) instead of refused.
  RunCheckpoint(const std::string& result, std::string settings, bool restart_stale = false);

  bool enabled() const { return !path_.empty(); }
  const std::string& path() const { return path_; }

  // The saved state, positioned after the tags; nothing when there is no checkpoint. Throws
  // CheckpointError for one of another binary or command, or a damaged one.
  std::optional<CheckpointReader> load() const;
  // Replaces the checkpoint atomically by `state` (OutputError when it cannot be written).
  void save(const CheckpointWriter& state) const;
  // The run is complete.
  void remove() const;

  // A hash of the running binary's bytes (/proc/self/exe), as 16 hex digits.
  static const std::string& binary_id();

  // The file's bytes for a payload (tags, state, end marker): magic, length, SHA-256, payload.
  static std::string file_bytes(const std::string& payload);
  // The largest checkpoint read: the machine's memory (no run that fits it saves more).
  static std::uint64_t byte_limit();

 private:
  std::string path_, settings_;
  bool restart_stale_;
};

}  // namespace micarl
