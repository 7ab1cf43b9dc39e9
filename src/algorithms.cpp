#include "algorithms.hpp"

namespace micarl {

// Each algorithm file provides one factory; the list below is the whole registry.

const std::vector<Algorithm>& algorithms() {
  static const std::vector<Algorithm> all = {
  };
  return all;
}

}  // namespace micarl
