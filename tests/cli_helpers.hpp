// Helpers of the end-to-end tests that run build/micarl (built by `make test`) and read back
// what it wrote.
#pragma once
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace micarl::testing {

// `build/micarl train ARGS`, stdout and stderr to the given files; the exit status (-1 if killed).
inline int run_trainer(const std::string& args, const std::string& out, const std::string& err) {
  const std::string command = "build/micarl train " + args + " >" + out + " 2>" + err;
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A bash command line (for ulimit, background processes, ...); its exit status (-1 if killed).
inline int run_shell(const std::string& command) {
  const std::string quoted = "'" + command + "'";  // the command must not contain single quotes
  const int status = std::system(("/bin/bash -c " + quoted).c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}


// True while process `pid` runs (a zombie, dead but not yet reaped, counts as ended).
inline bool process_alive(long pid) {
  const std::string stat = read_text("/proc/" + std::to_string(pid) + "/stat");
  const std::size_t paren = stat.rfind(')');
  return paren != std::string::npos && paren + 2 < stat.size() && stat[paren + 2] != 'Z';
}

inline std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream in(line);
  for (std::string x; std::getline(in, x, ',');) f.push_back(x);
  return f;
}

// A results file without its `seconds` column (the one figure that is not deterministic; the last
// but three in the baselines' files).
inline std::string without_seconds(const std::string& path) {
  const auto lines = read_lines(path);
  if (lines.empty()) return "";
  const auto header = split_fields(lines[0]);
  const std::size_t seconds = std::find(header.begin(), header.end(), "seconds") - header.begin();
  std::string out;
  for (const auto& line : lines) {
    const auto fields = split_fields(line);
    std::string kept;
    for (std::size_t k = 0; k < fields.size(); ++k)
      if (k != seconds) kept += (kept.empty() ? "" : ",") + fields[k];
    out += kept + "\n";
  }
  return out;
}

}  // namespace micarl::testing
