#include "common/input_checks.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "io/output_file.hpp"

namespace micarl {

namespace {

std::string real_text(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

}  // namespace

void check_output_path(const std::string& option, const std::string& path, const std::vector<std::string>& inputs) {
  const std::string named = option + " " + path;
  if (path.empty() || path.back() == '/') throw ConfigError(named + " is not a file name");
  struct stat out;
  const bool exists = ::stat(path.c_str(), &out) == 0;
  if (exists && S_ISDIR(out.st_mode)) throw ConfigError(named + " is a directory, not a file");
  // The result is renamed over the target at the end: a device or pipe (/dev/null, say) would be
  // replaced by a regular file, as root even /dev/null itself.
  if (exists && !S_ISREG(out.st_mode)) throw ConfigError(named + " is not a regular file (a device or pipe?)");
  if (exists)
    for (const auto& input : inputs) {
      struct stat in;
      if (::stat(input.c_str(), &in) == 0 && in.st_dev == out.st_dev && in.st_ino == out.st_ino)
        throw ConfigError(named + " is the input " + input + ": writing it would destroy it");
    }
  const std::string directory = directory_of(path);
  struct stat dir;
  if (::stat(directory.c_str(), &dir) != 0 || !S_ISDIR(dir.st_mode))
    throw ConfigError(named + ": the directory " + directory + " does not exist");
  if (::access(directory.c_str(), W_OK | X_OK) != 0)
    throw ConfigError(named + ": the directory " + directory + " is not writable (" + std::strerror(errno) + ")");
}

std::uint64_t parse_seed(const std::string& text) {
  const auto refuse = [&] {
    throw ConfigError("--seed must be an integer from 0 to 18446744073709551615 (got '" + printable(text) + "')");
  };
  if (text.empty() || text.size() > 20 || text.find_first_not_of("0123456789") != std::string::npos) refuse();
  std::uint64_t seed = 0;
  for (char c : text) {
    const std::uint64_t digit = static_cast<std::uint64_t>(c - '0');
    if (seed > (UINT64_MAX - digit) / 10) refuse();
    seed = seed * 10 + digit;
  }
  return seed;
}

void check_real_options(const po::variables_map& vm) {
  for (const auto& [name, value] : vm) {
    if (value.value().type() != typeid(double)) continue;
    const double x = value.as<double>();
    if (!std::isfinite(x) || std::fabs(x) > FLT_MAX || (x != 0 && std::fabs(x) < FLT_MIN))
      throw ConfigError("--" + name + " must be a finite number that a float can hold (|x| in [" + real_text(FLT_MIN) +
                        ", " + real_text(FLT_MAX) + "] or 0; got " + real_text(x) + ")");
  }
}

double machine_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kib = 0;
  std::string unit;
  while (in >> key >> kib >> unit)
    if (key == "MemTotal:") return kib * 1024;
  return 0;
}

std::string printable(const std::string& bytes) {
  std::string out;
  for (unsigned char c : bytes) {
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
    }
  }
  return out;
}

}  // namespace micarl
