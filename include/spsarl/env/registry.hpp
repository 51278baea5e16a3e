// The environment registry: ids to environments (`gymnasium.make` and `gymnasium.register`).
//
// The five built-in environments are always registered, first, each from the EnvSpec its instance
// describes and through the same table and checks as register_env. A program adds its own with
// register_env before it parses a config (for the full command line: before
// spsarl::cli::run_cli, include/spsarl/cli/cli.hpp); from then on `env.id` may name it in
// configs, `train`, `sweep`, under MPI and on resume, exactly like a built-in one:
//
//   spsarl::env::register_env<PointMass>(PointMass::spec());   // PointMass derives CustomEnv
//   return spsarl::cli::run_cli(argc, argv);
//
// Every rank of an MPI job must register the same environments (they run the same main).
// Registration is thread-safe; an id cannot be registered twice or removed.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "spsarl/env/env.hpp"
#include "spsarl/env/spec.hpp"

namespace spsarl::env {

/// Makes the environment registered as `id`, for example
/// `make("Acrobot-v1", {.max_episode_steps = 2000})`. Throws std::invalid_argument for an
/// unknown id (the message lists the known ones) or a max_episode_steps <= 0, for a parameter
/// (options.params) the environment does not declare (the built-ins declare none), and for a
/// registered environment whose instance does not match its registered spec. The factory of a
/// registered environment gets options.params completed with the spec's defaults.
[[nodiscard]] std::unique_ptr<Env> make(std::string_view id, const Options& options = {});

/// The ids `make` accepts: the built-in ones in a fixed order, then the registered ones in
/// registration order.
[[nodiscard]] std::vector<std::string> registered_ids();

/// The spec `id` was registered with (register_env), or nothing for a built-in or unknown id.
[[nodiscard]] std::optional<EnvSpec> registered_spec(std::string_view id);

/// The five Gymnasium environments spsarl ships (Acrobot-v1, MountainCar-v0,
/// MountainCarContinuous-v0, CartPole-v1, Pendulum-v1), in that order.
[[nodiscard]] std::span<const std::string_view> builtin_ids() noexcept;

/// Makes the environment of `spec` with `options` (the TimeLimit); called by `make`.
using EnvFactory = std::function<std::unique_ptr<Env>(const EnvSpec& spec, const Options& options)>;

/// Registers `factory` under spec.id. The spec is validated (env::validate) and the id must not
/// be taken; `make` then checks each instance against the spec (id, spaces, position indices,
/// state size), so a mismatch is reported when a config is checked, before any run starts.
/// Throws std::invalid_argument, naming the id, on any of these errors.
void register_env(EnvSpec spec, EnvFactory factory);

/// register_env for an environment type constructible as `E(const EnvSpec&, const Options&)`,
/// such as a class derived from env::CustomEnv.
template <class E>
void register_env(EnvSpec spec) {
  register_env(std::move(spec),
               [](const EnvSpec& s, const Options& o) -> std::unique_ptr<Env> { return std::make_unique<E>(s, o); });
}

}  // namespace spsarl::env
