#include "results/registry.hpp"

#include <sstream>
#include <stdexcept>

#include "io/provenance.hpp"

namespace micarl {

ExperimentRegistry read_registry(const std::string& path) {
  ExperimentRegistry r;
  r.path = path;
  // The key = value lines of a settings file (make ends a value at a `#`, as read_settings does).
  try {
    r.values = read_settings(path);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("registry ") + e.what());
  }
  if (r.values.empty()) throw std::invalid_argument("registry " + path + ": missing, unreadable or empty");
  return r;
}

std::vector<std::string> ExperimentRegistry::words(const std::string& key) const {
  const auto it = values.find(key);
  if (it == values.end()) throw std::invalid_argument("registry " + path + ": no " + key);
  std::istringstream in(it->second);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::vector<int> ExperimentRegistry::numbers(const std::string& key) const {
  std::vector<int> out;
  for (const auto& w : words(key)) {
    std::size_t used = 0;
    int x = 0;
    try {
      x = std::stoi(w, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != w.size()) throw std::invalid_argument("registry " + path + ": " + key + " holds '" + w + "', not a whole number");
    out.push_back(x);
  }
  return out;
}

std::string ExperimentRegistry::word(const std::string& key) const {
  const auto w = words(key);
  if (w.size() != 1) throw std::invalid_argument("registry " + path + ": " + key + " must be one word");
  return w[0];
}

}  // namespace micarl
