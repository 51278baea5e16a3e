// The baselines of the paper (ESN Q-learning, ESN SARSA, actor-critic) by run.method, for the
// `spsarl train` command. SPSA is built by the command itself (it needs an evaluator, serial or
// MPI); the baselines run serially in one process and need only the config.
#pragma once

#include <memory>
#include <string_view>

#include "spsarl/config/config.hpp"
#include "spsarl/train/algorithm.hpp"

namespace spsarl::train {

/// True for the methods make_baseline builds: "q", "sarsa", "actor_critic".
[[nodiscard]] bool is_baseline(std::string_view method) noexcept;

/// The baseline algorithm of config.run.method (baselines::TdAlgorithm for "q" and "sarsa",
/// baselines::ActorCriticAlgorithm for "actor_critic"), at iteration 0 (call restore() to
/// resume). Throws std::invalid_argument for any other method (including "spsa").
[[nodiscard]] std::unique_ptr<Algorithm> make_baseline(const config::Config& config);

}  // namespace spsarl::train
