#include "io/provenance.hpp"

#include <Eigen/Core>

#include <cerrno>
#include <cstdio>
#include <ctime>
#include <algorithm>
#include <fstream>
#include <stdexcept>
#include <vector>
#include <sstream>

#include "common/cpu_check.hpp"
#include "common/input_checks.hpp"
#include "common/product_blocking.hpp"

// Set by the Makefile for this file only (src/io/provenance.o is rebuilt whenever build/source-id
// changes: a commit, an edit): the source's commit and state, a hash of the source files, the
// compiler's flags.
#ifndef MICARL_SOURCE_COMMIT
#define MICARL_SOURCE_COMMIT "unknown"
#endif
#ifndef MICARL_SOURCE_DIRTY
#define MICARL_SOURCE_DIRTY "unknown"
#endif
#ifndef MICARL_SOURCE_SHA256
#define MICARL_SOURCE_SHA256 "unknown"
#endif
#ifndef MICARL_CXXFLAGS
#define MICARL_CXXFLAGS "unknown"
#endif
#ifndef MICARL_MARCH
#define MICARL_MARCH "unknown"
#endif

namespace micarl {
namespace {

std::string& command_line() {
  static std::string text;
  return text;
}

// A word of the command line as a POSIX shell reads it back.
std::string shell_quoted(const std::string& word) {
  if (!word.empty() && word.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789"
                                              "_-+=./:,@%") == std::string::npos)
    return word;
  std::string q = "'";
  for (char c : word) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// A value on one line: a newline or carriage return in it becomes a space.
std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

}  // namespace

// The CPU as /proc/cpuinfo describes its first core: the model name with its family and model
// numbers ("AMD EPYC (family 25, model 1)"; a cloud's model name alone is often the same for
// two generations), and which of the vector extensions that shape the kernels' speed it has.
CpuDescription describe_cpu(const std::string& cpuinfo_path) {
  std::ifstream in(cpuinfo_path);
  std::string line, name, family, model;
  std::vector<std::string> flags;
  const auto value = [&line]() {
    const auto colon = line.find(':');
    if (colon == std::string::npos) return std::string();
    const auto start = line.find_first_not_of(" \t", colon + 1);
    return start == std::string::npos ? std::string() : line.substr(start);
  };
  const auto key_is = [&line](const std::string& key) {
    return line.rfind(key, 0) == 0 && line.find_first_not_of(" \t", key.size()) != std::string::npos &&
           line[line.find_first_not_of(" \t", key.size())] == ':';
  };
  while (std::getline(in, line)) {
    if (line.empty() && !name.empty()) break;  // the end of the first core's paragraph
    if (key_is("model name")) name = value();
    else if (key_is("cpu family")) family = value();
    else if (key_is("model")) model = value();
    else if (key_is("flags")) {
      std::istringstream words(value());
      for (std::string w; words >> w;) flags.push_back(w);
    }
  }
  CpuDescription cpu;
  cpu.model = name.empty() ? "unknown" : name;
  if (!family.empty() && !model.empty()) cpu.model += " (family " + family + ", model " + model + ")";
  for (const char* x : {"fma", "avx2", "avx512f", "avx512bw", "avx512vl", "avx512_bf16"})
    if (std::find(flags.begin(), flags.end(), x) != flags.end()) cpu.vector_extensions += (cpu.vector_extensions.empty() ? "" : " ") + std::string(x);
  if (cpu.vector_extensions.empty()) cpu.vector_extensions = "none of fma avx2 avx512f avx512bw avx512vl avx512_bf16";
  return cpu;
}

void record_command_line(int argc, char** argv) {
  std::string text;
  for (int i = 0; i < argc; ++i) text += (i ? " " : "") + shell_quoted(argv[i]);
  command_line() = text;
}

std::string build_isa() {
  std::string isa =
#if defined(__x86_64__)
      "x86-64";
#elif defined(__aarch64__)
      "aarch64";
#else
      "other";
#endif
  // Every extension the compiler may use (src/common/cpu_check.cpp, which refuses a CPU without one).
  std::size_t count = 0;
  const CpuFeature* used = cpu_features_used(count);
  for (std::size_t i = 0; i < count; ++i) isa += std::string("+") + used[i].name;
#ifdef MICARL_PORTABLE_KERNELS
  isa += "+portable-kernels";
#endif
  return isa;
}

std::string build_info_text() {
  std::ostringstream out;
  out << "source_commit = " << MICARL_SOURCE_COMMIT << "\n"
      << "source_uncommitted_changes = " << MICARL_SOURCE_DIRTY << "\n"
      << "source_sha256 = " << MICARL_SOURCE_SHA256 << "\n"
#ifdef __clang__
      << "compiler = clang " << one_line(__VERSION__) << "\n"
#else
      << "compiler = g++ " << one_line(__VERSION__) << "\n"
#endif
      << "cxxflags = " << MICARL_CXXFLAGS << "\n"
      << "march = " << MICARL_MARCH << "\n"
      << "isa = " << build_isa() << "\n"
      // The L1 size Eigen's products block by (src/common/product_blocking.hpp: main pins it).
      << "eigen_l1_cache = " << Eigen::l1CacheSize() << (product_blocking_pinned() ? " (pinned)" : " (this CPU's, not pinned)") << "\n";
  return out.str();
}

std::string provenance_text(double wall_seconds, bool resumed) {
  const CpuDescription cpu = describe_cpu();
  std::ostringstream out;
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%.1f", wall_seconds);
  out << "# Where this result comes from (written by build/micarl when the run completed).\n"
      << build_info_text()
      << "cpu = " << one_line(cpu.model) << "\n"
      << "cpu_vector_extensions = " << one_line(cpu.vector_extensions) << "\n"
      << "finished = " << utc_now() << "\n"
      << "wall_seconds = " << seconds << "\n"
      << "resumed_from_checkpoint = " << (resumed ? "yes" : "no") << "\n"
      << "command = " << one_line(command_line()) << "\n";
  return out.str();
}

std::string provenance_path(const std::string& results_path) {
  const std::string ext = ".csv";
  if (results_path.size() > ext.size() && results_path.compare(results_path.size() - ext.size(), ext.size(), ext) == 0)
    return results_path.substr(0, results_path.size() - ext.size()) + ".provenance";
  return results_path + ".provenance";
}

std::map<std::string, std::string> read_provenance(const std::string& path) {
  std::map<std::string, std::string> values;
  // Read whole first: a FIFO or device is refused before it is opened for reading (no hang).
  std::istringstream in;
  try {
    in.str(read_input_file(path, kConfigFileLimit));
  } catch (const InputFileError& e) {
    if (e.error) return values;  // missing or unreadable: no provenance, as before
    throw std::invalid_argument(e.what());
  }
  const auto trimmed = [](const std::string& s) {
    const auto first = s.find_first_not_of(" \t\r"), last = s.find_last_not_of(" \t\r");
    return first == std::string::npos ? std::string() : s.substr(first, last - first + 1);
  };
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    const std::string text = trimmed(line);
    if (text.empty() || text[0] == '#') continue;
    const auto eq = text.find('=');
    if (eq == std::string::npos) throw std::invalid_argument(path + ":" + std::to_string(number) + ": not a key = value line");
    values[trimmed(text.substr(0, eq))] = trimmed(text.substr(eq + 1));
  }
  return values;
}

std::map<std::string, std::string> read_settings(const std::string& path) {
  auto values = read_provenance(path);
  for (auto& [key, value] : values) {
    value = value.substr(0, value.find('#'));
    value.erase(value.find_last_not_of(" \t") + 1);
  }
  return values;
}

}  // namespace micarl
