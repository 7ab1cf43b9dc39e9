// The registry of environments by Gymnasium id.
#include "cartpole.hpp"

namespace micarl {

const std::vector<std::string>& environment_ids() {
  static const std::vector<std::string> ids = {"CartPole-v1"};
  return ids;
}

std::unique_ptr<Environment> make_environment(const std::string& id) {
  if (id == "CartPole-v1") return std::make_unique<CartPole>();
  std::string known;
  for (const auto& k : environment_ids()) known += " " + k;
  throw std::invalid_argument("unknown environment '" + id + "' (known:" + known + ")");
}

}  // namespace micarl
