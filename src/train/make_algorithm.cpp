// run.method → baseline algorithm.
#include "spsarl/train/make_algorithm.hpp"

#include <stdexcept>
#include <string>

#include "spsarl/baselines/actor_critic_algorithm.hpp"
#include "spsarl/baselines/td_algorithm.hpp"

namespace spsarl::train {

bool is_baseline(std::string_view method) noexcept {
  return method == "q" || method == "sarsa" || method == "actor_critic";
}

std::unique_ptr<Algorithm> make_baseline(const config::Config& config) {
  const std::string& m = config.run.method;
  if (m == "q" || m == "sarsa") return std::make_unique<baselines::TdAlgorithm>(config);
  if (m == "actor_critic") return std::make_unique<baselines::ActorCriticAlgorithm>(config);
  throw std::invalid_argument("make_baseline: run.method '" + m + "' is not a baseline (q, sarsa, actor_critic)");
}

}  // namespace spsarl::train
