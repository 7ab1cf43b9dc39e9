#include "io/checkpoint.hpp"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <limits>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "common/input_checks.hpp"
#include "io/output_file.hpp"
#include "io/sha256.hpp"

namespace micarl {

namespace {

const char kMagic[] = "micarl checkpoint 2\n";
constexpr std::size_t kHeaderSize = sizeof kMagic - 1 + 8 + 32;  // magic, payload length, SHA-256
const char kEnd[] = "end of checkpoint\n";

std::string value_text(const boost::any& v) {
  if (v.type() == typeid(int)) return std::to_string(boost::any_cast<int>(v));
  if (v.type() == typeid(long)) return std::to_string(boost::any_cast<long>(v));
  if (v.type() == typeid(bool)) return boost::any_cast<bool>(v) ? "true" : "false";
  if (v.type() == typeid(std::string)) return boost::any_cast<std::string>(v);
  if (v.type() == typeid(double)) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", boost::any_cast<double>(v));
    return buf;
  }
  return "?";
}

// FNV-1a, 64 bits.
std::uint64_t hash_bytes(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

// The first line where two settings texts differ, for the message.
std::string first_difference(const std::string& saved, const std::string& now) {
  std::istringstream a(saved), b(now);
  std::string x, y;
  while (true) {
    const bool more_a = static_cast<bool>(std::getline(a, x)), more_b = static_cast<bool>(std::getline(b, y));
    if (!more_a && !more_b) return "";
    if (!more_a) x = "(nothing)";
    if (!more_b) y = "(nothing)";
    if (x != y) return "the checkpoint's " + x + ", this run's " + y;
  }
}

}  // namespace

std::string run_settings(const po::variables_map& vm, const RunSpec& spec) {
  std::string text = "seed=" + std::to_string(spec.seed) + "\n";
  for (const auto& [name, value] : vm) {  // sorted by name
    if (name == "out" || name == "quiet" || name == "config" || name == "stop-with-parent" || name == "help" ||
        name == "seed" || name == "restart-stale-checkpoint" || name == "estimate-seconds" ||
        name == "print-settings")  // (none shapes the results)
      continue;
    text += name + "=" + value_text(value.value()) + "\n";
  }
  return text;
}

void CheckpointWriter::put_environment(const Environment& env) {
  std::vector<double> state(env.state_size());
  env.get_state(state.data());
  put_vector(state);
  put_value<std::int64_t>(env.elapsed_steps());
}

void CheckpointReader::get_environment(Environment& env) {
  const auto state = get_vector<double>();
  if (static_cast<int>(state.size()) != env.state_size()) fail("an environment state of the wrong size");
  for (double x : state)
    if (!std::isfinite(x)) fail("an environment state that is not finite");
  const auto elapsed = get_value<std::int64_t>();
  if (elapsed < 0 || elapsed > std::numeric_limits<int>::max()) fail("an environment step count out of range");
  env.set_state(state.data());
  env.set_elapsed_steps(static_cast<int>(elapsed));
}

const char* CheckpointReader::take(std::size_t n) {
  if (n > bytes_.size() - offset_) fail("cut short");
  const char* p = bytes_.data() + offset_;
  offset_ += n;
  return p;
}

void CheckpointReader::fail(const std::string& what) const {
  throw CheckpointError("checkpoint " + path_ + " is damaged (" + what + "): remove it to start the run over (rm '" +
                        path_ + "')");
}

void CheckpointReader::expect_end() {
  if (std::string(take(sizeof kEnd - 1), sizeof kEnd - 1) != kEnd || offset_ != bytes_.size()) fail("no end marker");
}

const std::string& RunCheckpoint::binary_id() {
  static const std::string id = [] {
    std::ifstream in("/proc/self/exe", std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    char buf[24];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(hash_bytes(bytes.str())));
    return std::string(buf);
  }();
  return id;
}

RunCheckpoint::RunCheckpoint(const std::string& result, std::string settings, bool restart_stale)
    : path_(result.empty() ? "" : result + ".checkpoint"), settings_(std::move(settings)), restart_stale_(restart_stale) {
  if (enabled()) remove_stale_temporaries(path_);
}

std::uint64_t RunCheckpoint::byte_limit() {
  const double memory = machine_memory_bytes();
  return memory > 0 ? static_cast<std::uint64_t>(memory) : std::uint64_t(64) << 30;
}

std::string RunCheckpoint::file_bytes(const std::string& payload) {
  std::string bytes(kMagic, sizeof kMagic - 1);
  const std::uint64_t size = payload.size();
  bytes.append(reinterpret_cast<const char*>(&size), sizeof size);
  const auto digest = sha256(payload);
  bytes.append(reinterpret_cast<const char*>(digest.data()), digest.size());
  return bytes + payload;
}

std::optional<CheckpointReader> RunCheckpoint::load() const {
  if (!enabled()) return std::nullopt;
  const auto damaged = [&](const std::string& what) {
    return CheckpointError("checkpoint " + path_ + " is damaged (" + what + "): remove it to start the run over (rm '" +
                           path_ + "')");
  };
  std::string bytes;
  try {
    bytes = read_input_file(path_, byte_limit());  // a FIFO or device refused before it is opened for reading
  } catch (const InputFileError& e) {
    if (e.error == ENOENT) return std::nullopt;
    throw damaged(e.what());
  }
  // The whole payload's checksum, before any of it is read.
  static const std::string kOlderMagic = "micarl checkpoint 1\n";  // before the checksum: another build
  if (bytes.compare(0, kOlderMagic.size(), kOlderMagic) == 0) {
    if (restart_stale_) {
      std::fprintf(stderr, "micarl: checkpoint %s was written by another build of micarl: starting the run over\n",
                   path_.c_str());
      return std::nullopt;
    }
    throw CheckpointError("checkpoint " + path_ + " was written by another build of micarl (an older checkpoint format): "
                          "it is not used; remove it to start the run over");
  }
  if (bytes.compare(0, sizeof kMagic - 1, kMagic) != 0) throw damaged("not a micarl checkpoint");
  if (bytes.size() < kHeaderSize) throw damaged("cut short");
  std::uint64_t size;
  std::memcpy(&size, bytes.data() + sizeof kMagic - 1, sizeof size);
  if (size != bytes.size() - kHeaderSize)
    throw damaged(bytes.size() - kHeaderSize < size ? "cut short" : "its length is not the one it states");
  const auto digest = sha256(bytes.data() + kHeaderSize, bytes.size() - kHeaderSize);
  if (std::memcmp(digest.data(), bytes.data() + sizeof kMagic - 1 + 8, digest.size()) != 0)
    throw damaged("its SHA-256 checksum does not match its contents");
  CheckpointReader r(path_, std::move(bytes), kHeaderSize);
  const std::string binary = r.get_string(), settings = r.get_string();
  if (binary != binary_id() && restart_stale_) {
    std::fprintf(stderr, "micarl: checkpoint %s was written by another build of micarl: starting the run over\n",
                 path_.c_str());
    return std::nullopt;
  }
  if (binary != binary_id())
    throw CheckpointError("checkpoint " + path_ + " was written by another build of micarl (binary " + binary +
                          ", this one " + binary_id() + "): it is not used; remove it to start the run over");
  if (settings != settings_)
    throw CheckpointError("checkpoint " + path_ + " belongs to another command (" + first_difference(settings, settings_) +
                          "): it is not used; run that command to resume, or remove the checkpoint to start over");
  return r;
}

void RunCheckpoint::save(const CheckpointWriter& state) const {
  if (!enabled()) return;
  OutputFile file(path_, /*lock=*/false);  // the run holds its result's lock
  CheckpointWriter payload;
  payload.put_string(binary_id());
  payload.put_string(settings_);
  file.write(file_bytes(payload.bytes() + state.bytes() + std::string(kEnd, sizeof kEnd - 1)));
  file.commit();
}

void discard_checkpoint(const std::string& result) {
  try {
    const WriterLock lock(result);
    RunCheckpoint(result, "").remove();
  } catch (const OutputError&) {  // another run writes this result now: its checkpoint is its own
  }
}

void RunCheckpoint::remove() const {
  if (enabled()) ::unlink(path_.c_str());
}

}  // namespace micarl
