// The environment registry: Gymnasium ids to concrete environments (`gymnasium.make`).
#pragma once

#include <memory>
#include <span>
#include <string_view>

#include "spsarl/env/env.hpp"

namespace spsarl::env {

/// Makes the environment registered as `id`, for example
/// `make("Acrobot-v1", {.max_episode_steps = 2000})`. Throws std::invalid_argument for an
/// unknown id (the message lists the known ones) or a max_episode_steps <= 0.
[[nodiscard]] std::unique_ptr<Env> make(std::string_view id, const Options& options = {});

/// The ids `make` accepts, in a fixed order.
[[nodiscard]] std::span<const std::string_view> registered_ids() noexcept;

}  // namespace spsarl::env
