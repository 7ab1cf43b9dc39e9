#include "io/checkpoint.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "io/output_file.hpp"

namespace micarl {

namespace {

const char kMagic[] = "micarl checkpoint 1\n";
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
  env.set_state(state.data());
  env.set_elapsed_steps(static_cast<int>(get_value<std::int64_t>()));
}

const char* CheckpointReader::take(std::size_t n) {
  if (n > bytes_.size() - offset_) fail("cut short");
  const char* p = bytes_.data() + offset_;
  offset_ += n;
  return p;
}

void CheckpointReader::fail(const std::string& what) const {
  throw CheckpointError("checkpoint " + path_ + " is damaged (" + what + "): remove it to start the run over");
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

std::optional<CheckpointReader> RunCheckpoint::load() const {
  if (!enabled()) return std::nullopt;
  std::ifstream in(path_, std::ios::binary);
  if (!in) {
    if (errno == ENOENT) return std::nullopt;
    throw CheckpointError("cannot read checkpoint " + path_ + ": " + std::strerror(errno));
  }
  std::stringstream text;
  text << in.rdbuf();
  const bool magic = text.str().compare(0, sizeof kMagic - 1, kMagic) == 0;
  CheckpointReader r(path_, text.str(), sizeof kMagic - 1);
  if (!magic) r.fail("not a micarl checkpoint");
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
  file.write(kMagic, sizeof kMagic - 1);
  CheckpointWriter tags;
  tags.put_string(binary_id());
  tags.put_string(settings_);
  file.write(tags.bytes());
  file.write(state.bytes());
  file.write(kEnd, sizeof kEnd - 1);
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
