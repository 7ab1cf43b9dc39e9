// The registry of environments by Gymnasium id.
#include "acrobot.hpp"
#include "cartpole.hpp"
#include "mountain_car.hpp"
#include "pendulum.hpp"

namespace micarl {

const std::vector<std::string>& environment_ids() {
  static const std::vector<std::string> ids = {"CartPole-v1", "Acrobot-v1", "Pendulum-v1",
                                               "MountainCar-v0"};
  return ids;
}

std::unique_ptr<Environment> make_environment(const std::string& id) {
  if (id == "CartPole-v1") return std::make_unique<CartPole>();
  if (id == "Acrobot-v1") return std::make_unique<Acrobot>();
  if (id == "Pendulum-v1") return std::make_unique<Pendulum>();
  if (id == "MountainCar-v0") return std::make_unique<MountainCar>();
  std::string known;
  for (const auto& k : environment_ids()) known += " " + k;
  throw std::invalid_argument("unknown environment '" + id + "' (known:" + known + ")");
}

}  // namespace micarl
