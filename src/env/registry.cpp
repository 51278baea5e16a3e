// The environment registry (see registry.hpp).
#include "spsarl/env/registry.hpp"

#include <array>
#include <stdexcept>
#include <string>

#include "spsarl/env/acrobot.hpp"
#include "spsarl/env/cartpole.hpp"
#include "spsarl/env/mountain_car.hpp"
#include "spsarl/env/mountain_car_continuous.hpp"
#include "spsarl/env/pendulum.hpp"

namespace spsarl::env {
namespace {

constexpr std::array<std::string_view, 5> kIds = {
    Acrobot::kId, MountainCar::kId, MountainCarContinuous::kId, CartPole::kId, Pendulum::kId};

}  // namespace

std::unique_ptr<Env> make(std::string_view id, const Options& options) {
  if (id == Acrobot::kId) return std::make_unique<Acrobot>(options);
  if (id == MountainCar::kId) return std::make_unique<MountainCar>(options);
  if (id == MountainCarContinuous::kId) return std::make_unique<MountainCarContinuous>(options);
  if (id == CartPole::kId) return std::make_unique<CartPole>(options);
  if (id == Pendulum::kId) return std::make_unique<Pendulum>(options);
  std::string message = "unknown environment id '" + std::string(id) + "'; known ids:";
  for (std::size_t i = 0; i < kIds.size(); ++i) {
    message += (i == 0 ? " " : ", ");
    message += kIds[i];
  }
  throw std::invalid_argument(message);
}

std::span<const std::string_view> registered_ids() noexcept { return kIds; }

}  // namespace spsarl::env
