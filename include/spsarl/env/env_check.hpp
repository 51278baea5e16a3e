// `spsarl check-env ID`: what Gymnasium's env_checker does, for a built-in or registered
// environment. It plays episodes with uniformly random actions and reports, check by check:
//   spec        the instance against its registered spec (built-ins: the spec they describe),
//               and that spec's consistency (sizes, bounds, position indices, action space)
//   reset       no throw, an observation of the declared size, elapsed_steps() = 0
//   observations  every one finite and inside the declared bounds (with the first that is not)
//   step        no throw, a finite reward
//   time limit  elapsed_steps() counts the steps; truncated exactly at the TimeLimit, never later
//   after the end  a step after the episode ended is refused (a warning if not)
//   determinism the same seed gives the same trajectory, bit for bit: on a new instance, on the
//               same instance after other episodes, and on a clone() taken mid-episode
//   seeds       different seeds give different episodes (a warning if every one is the same)
// The episode seeds are seed, seed + 1, ...: the reset seed an EnvError names can be replayed.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "spsarl/env/env.hpp"

namespace spsarl::env {

struct EnvCheckItem {
  enum class Status { kOk, kWarn, kFail };
  Status status = Status::kOk;
  std::string name;    ///< the check, e.g. "determinism"
  std::string detail;  ///< what was checked, or the first problem found
};

struct EnvCheckReport {
  std::string id;
  std::string description;  ///< the spaces, the TimeLimit and the parameters, one line
  std::vector<EnvCheckItem> items;
  [[nodiscard]] int count(EnvCheckItem::Status s) const noexcept;
  [[nodiscard]] bool passed() const noexcept { return count(EnvCheckItem::Status::kFail) == 0; }
};

/// Runs the checks on env::make(id, options): `episodes` episodes (at least 1) with reset seeds
/// seed, seed + 1, ... and random actions. Never throws for a faulty environment (that is a
/// failed check); a make that fails is the one failed item "make".
[[nodiscard]] EnvCheckReport check_env(std::string_view id, const Options& options, std::uint64_t seed, int episodes);

}  // namespace spsarl::env
