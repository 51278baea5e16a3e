// `spsarl check-env ID`: env::check_env (spsarl/env/env_check.hpp) on a built-in or registered
// environment, printed as one line per check.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace spsarl::app {

struct CheckEnvOptions {
  std::string id;                               ///< the env id (or take it from `config`)
  std::optional<std::filesystem::path> config;  ///< a training config: its [env] section
  std::vector<std::string> sets;                ///< env.params.NAME=V, env.max_episode_steps=N
  std::string seed = "0";                       ///< first reset seed, 0 .. 2^64-1
  int episodes = 10;
};

/// Prints the report to stdout; returns 0 if every check passed (warnings allowed), 1 if one
/// failed or the arguments are bad (the message on stderr).
int run_check_env(const CheckEnvOptions& options);

}  // namespace spsarl::app
