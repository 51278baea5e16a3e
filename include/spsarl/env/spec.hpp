// What an environment declares about itself, Gymnasium-style (`gymnasium.register` with its
// spaces): the id, the observation Box, the position indices of the partially observable view,
// the action space (Discrete(n) or a Box of continuous actions) and the default TimeLimit.
//
// A user-defined environment hands one to env::register_env (registry.hpp), which checks it
// once, and to env::CustomEnv (custom_env.hpp), which implements the Env interface from it.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "spsarl/env/env.hpp"

namespace spsarl::env {

/// The interval every episode's undiscounted return lies in.
struct ReturnRange {
  double low = 0.0;
  double high = 0.0;
};

struct EnvSpec {
  /// The id `env.id` names, for example "PointMassNoVel-v0": no whitespace, not a built-in's.
  std::string id;
  /// The parameters a config may set under `[env.params]` (for example a corridor's length),
  /// with their defaults; names of letters, digits and '_'. The factory reads them from
  /// Options::params. A name a config sets but the spec does not declare is refused.
  std::map<std::string, double> params;

  /// Observation Box, one bound per component (any number of components). Infinite bounds are
  /// allowed; such a component is passed to the ESN unscaled (ObservationFilter).
  std::vector<double> observation_low;
  std::vector<double> observation_high;
  /// Components kept by `env.observation = "positions"` (the partially observable view: the
  /// ones that carry no velocity), in the order the ESN sees them; distinct, in range, at least
  /// one. `env.observation = "full"` keeps every component.
  std::vector<int> position_indices;

  /// Discrete(num_actions): num_actions >= 1 and no action bounds. Continuous: num_actions = 0
  /// and one finite bound pair per action dimension (action_dim = action_low.size()).
  int num_actions = 0;
  std::vector<double> action_low;
  std::vector<double> action_high;

  /// Whether CustomEnv::step clips a continuous action to the bounds before the dynamics see
  /// it, as Gymnasium's Box environments do. Gymnasium's MuJoCo environments do not: the
  /// simulator clamps its controls, and the control cost is of the action as given.
  bool clip_actions = true;
  /// Size of Env::state() (what set_state takes), at least 1.
  int state_dim = 0;
  /// The TimeLimit when `env.max_episode_steps` is "default"; at least 1.
  int max_episode_steps = 0;
  /// Optional: the range of an episode's return (finite, low < high), for every TimeLimit the
  /// environment is run with. Runs record it in their log (run attributes env_return_min and
  /// env_return_max), and the analysis scripts clip confidence bands to it, as they do with the
  /// ranges they know for the built-in environments. Unset: no clipping.
  std::optional<ReturnRange> return_range;

  [[nodiscard]] int observation_dim() const noexcept { return static_cast<int>(observation_low.size()); }
  [[nodiscard]] ActionType action_type() const noexcept {
    return num_actions > 0 ? ActionType::kDiscrete : ActionType::kContinuous;
  }
  [[nodiscard]] int action_dim() const noexcept { return static_cast<int>(action_low.size()); }
};

/// Throws std::invalid_argument naming the spec's id and the first problem found (bound sizes
/// that differ, low > high, NaN bounds, a position index out of range or repeated, a discrete
/// space with action bounds, a continuous one without, non-finite or empty action bounds, ...).
void validate(const EnvSpec& spec);

/// The spec an environment instance describes (its id, spaces, state size and current TimeLimit;
/// the return range of a CustomEnv's spec).
[[nodiscard]] EnvSpec spec_of(const Env& env);

/// The return range `env` declares: its spec's, for an environment derived from CustomEnv;
/// nothing for the built-in ones (the analysis scripts know theirs) and for other classes.
[[nodiscard]] std::optional<ReturnRange> declared_return_range(const Env& env);

}  // namespace spsarl::env
