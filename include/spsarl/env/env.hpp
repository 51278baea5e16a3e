// The environment interface: Gymnasium's reset/step contract with the TimeLimit wrapper built in.
//
// Concrete environments (acrobot.hpp, mountain_car.hpp, ...) are `final` classes whose step is
// inline, so code that knows the type pays no virtual call; rollouts and tools that do not know
// it use this interface. Observations, states and actions are exposed as spans over storage the
// environment owns, so no step allocates. Sizes are not limited: callers (the observation filter,
// the rollout) size their buffers once from observation_dim() and action_dim(), never per step.
// A user-defined environment implements this interface (most easily through env::CustomEnv,
// custom_env.hpp) and is added to the registry with env::register_env (registry.hpp).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace spsarl::env {

enum class ActionType { kDiscrete, kContinuous };

/// What `step` returned, apart from the observation (read it with `observation()`).
struct StepResult {
  double reward = 0.0;
  bool terminated = false;  ///< the environment's own terminal state
  bool truncated = false;   ///< the time limit was reached (may be true with `terminated`)
  [[nodiscard]] bool done() const noexcept { return terminated || truncated; }
};

/// Options of the registry's `make`; unset fields keep Gymnasium's defaults.
struct Options {
  std::optional<int> max_episode_steps{};  ///< overrides the TimeLimit (the paper's Acrobot uses 2000)
  /// Values of the parameters a registered environment declares (EnvSpec::params; a config's
  /// `[env.params]`). `make` refuses a name the spec does not declare and fills in the default
  /// of every declared one not given, so a factory finds all of its parameters here.
  std::map<std::string, double, std::less<>> params{};

  /// The value of parameter `name`; throws std::invalid_argument if it is not there.
  [[nodiscard]] double param(std::string_view name) const;
};

class Env {
 public:
  virtual ~Env() = default;

  /// The Gymnasium id, for example "Acrobot-v1".
  [[nodiscard]] virtual std::string_view id() const noexcept = 0;

  [[nodiscard]] virtual int observation_dim() const noexcept = 0;
  /// Bounds of the observation space (may be ±infinity, as for CartPole's velocities).
  [[nodiscard]] virtual std::span<const double> observation_low() const noexcept = 0;
  [[nodiscard]] virtual std::span<const double> observation_high() const noexcept = 0;
  /// Indices of the observation components that carry no velocity (the partially observable
  /// view, experiments/METHOD.md#partially-observable-views: Acrobot cos/sin, cars' position).
  [[nodiscard]] virtual std::span<const int> position_indices() const noexcept = 0;

  [[nodiscard]] virtual ActionType action_type() const noexcept = 0;
  /// Number of discrete actions (0 for a continuous environment).
  [[nodiscard]] virtual int num_actions() const noexcept = 0;
  /// Dimension of a continuous action (0 for a discrete environment).
  [[nodiscard]] virtual int action_dim() const noexcept = 0;
  [[nodiscard]] virtual std::span<const double> action_low() const noexcept = 0;
  [[nodiscard]] virtual std::span<const double> action_high() const noexcept = 0;

  [[nodiscard]] virtual int max_episode_steps() const noexcept = 0;
  [[nodiscard]] virtual int elapsed_steps() const noexcept = 0;

  /// Starts an episode. The initial state is drawn from the keyed RNG stream of `seed`
  /// (rng::Purpose::kEnvInternal), so equal seeds give equal episodes. Returns the observation.
  virtual std::span<const double> reset(std::uint64_t seed) = 0;
  /// One step with a discrete action. Throws std::invalid_argument for an action out of range
  /// or when called on a continuous environment.
  virtual StepResult step(int action) = 0;
  /// One step with a continuous action, clipped to the bounds as Gymnasium does. Throws
  /// std::invalid_argument for NaN, a wrong size, or when called on a discrete environment.
  virtual StepResult step(std::span<const double> action) = 0;

  /// The observation returned by the last reset or step (values Gymnasium keeps as float32 are
  /// rounded to float32).
  [[nodiscard]] virtual std::span<const double> observation() const noexcept = 0;
  /// The full internal state (`env.unwrapped.state` in Gymnasium).
  [[nodiscard]] virtual std::span<const double> state() const noexcept = 0;
  /// Sets the internal state and recomputes the observation; the elapsed step count is left
  /// unchanged unless `elapsed_steps` is given. Throws std::invalid_argument on a wrong size.
  virtual void set_state(std::span<const double> state, std::optional<int> elapsed_steps = {}) = 0;

  [[nodiscard]] virtual std::unique_ptr<Env> clone() const = 0;
};

}  // namespace spsarl::env
