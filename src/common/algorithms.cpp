#include "common/algorithms.hpp"

namespace micarl {

// Each algorithm file provides one factory; the list below is the whole registry.
Algorithm micarl_algorithm();  // src/micarl/micarl.cpp
Algorithm dqn_algorithm();  // src/baselines/dqn.cpp
Algorithm a2c_algorithm();  // src/baselines/a2c.cpp

const std::vector<Algorithm>& algorithms() {
  static const std::vector<Algorithm> all = {
      micarl_algorithm(),
      dqn_algorithm(),
      a2c_algorithm(),
  };
  return all;
}

}  // namespace micarl
