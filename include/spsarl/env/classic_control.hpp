// Shared machinery of the five classic-control environments: Gymnasium's TimeLimit and
// OrderEnforcing wrappers, fixed-size state/observation storage, set_state and clone. Each
// environment header (acrobot.hpp, ...) derives a `final` class from one of these templates and
// supplies only its dynamics, so a caller that knows the concrete type gets an inline step.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string_view>

#include "spsarl/env/env.hpp"

namespace spsarl::env::detail {

// Error paths live out of line (src/env/classic_control.cpp) so the inline steps stay small.
[[noreturn]] void throw_step_before_reset(std::string_view id);
[[noreturn]] void throw_step_after_done(std::string_view id);
[[noreturn]] void throw_discrete_action_out_of_range(std::string_view id, int action, int n);
[[noreturn]] void throw_wrong_action_kind(std::string_view id, bool env_is_discrete);
[[noreturn]] void throw_wrong_action_size(std::string_view id, std::size_t size, int expected);
[[noreturn]] void throw_nan_action(std::string_view id);
[[noreturn]] void throw_wrong_state_size(std::string_view id, std::size_t size, int expected);
[[noreturn]] void throw_negative_elapsed(std::string_view id, int elapsed);
/// The TimeLimit of `options`, or `default_steps`; throws std::invalid_argument if <= 0.
[[nodiscard]] int checked_max_episode_steps(std::string_view id, const Options& options,
                                            int default_steps);

/// Base of every classic-control environment. `Derived` provides `kId`, `kObservationLow`,
/// `kObservationHigh`, `kPositionIndices` (static constexpr arrays) and
/// `void update_observation() noexcept` (recompute obs_ from state_).
///
/// Episode protocol (Gymnasium's OrderEnforcing + TimeLimit, made strict): `step` before the
/// first `reset`/`set_state` throws std::logic_error, and so does a `step` after a step that
/// returned done() (Gymnasium only warns there and its result is documented as undefined).
/// `truncated` is set when the elapsed step count reaches max_episode_steps, also on the step
/// that terminates. `set_state` makes the environment steppable again.
template <class Derived, int kStateDim, int kObsDim>
class ClassicControlEnv : public Env {
 public:
  [[nodiscard]] std::string_view id() const noexcept final { return Derived::kId; }
  [[nodiscard]] int observation_dim() const noexcept final { return kObsDim; }
  [[nodiscard]] std::span<const double> observation_low() const noexcept final {
    return Derived::kObservationLow;
  }
  [[nodiscard]] std::span<const double> observation_high() const noexcept final {
    return Derived::kObservationHigh;
  }
  [[nodiscard]] std::span<const int> position_indices() const noexcept final {
    return Derived::kPositionIndices;
  }
  [[nodiscard]] int max_episode_steps() const noexcept final { return max_steps_; }
  [[nodiscard]] int elapsed_steps() const noexcept final { return elapsed_; }
  [[nodiscard]] std::span<const double> observation() const noexcept final { return obs_; }
  [[nodiscard]] std::span<const double> state() const noexcept final { return state_; }

  void set_state(std::span<const double> state, std::optional<int> elapsed_steps = {}) final {
    if (state.size() != static_cast<std::size_t>(kStateDim)) {
      throw_wrong_state_size(Derived::kId, state.size(), kStateDim);
    }
    if (elapsed_steps && *elapsed_steps < 0) throw_negative_elapsed(Derived::kId, *elapsed_steps);
    std::copy(state.begin(), state.end(), state_.begin());
    if (elapsed_steps) elapsed_ = *elapsed_steps;
    static_cast<Derived*>(this)->update_observation();
    phase_ = Phase::kRunning;
  }

  [[nodiscard]] std::unique_ptr<Env> clone() const final {
    return std::make_unique<Derived>(static_cast<const Derived&>(*this));
  }

  /// True once a step returned done() (until the next reset or set_state).
  [[nodiscard]] bool episode_over() const noexcept { return phase_ == Phase::kDone; }

 protected:
  explicit ClassicControlEnv(int max_episode_steps) noexcept : max_steps_(max_episode_steps) {}

  /// Starts an episode after the derived reset has filled state_.
  void start_episode() noexcept {
    elapsed_ = 0;
    phase_ = Phase::kRunning;
    static_cast<Derived*>(this)->update_observation();
  }
  /// Throws unless a step may be taken now.
  void check_steppable() const {
    if (phase_ != Phase::kRunning) [[unlikely]] {
      if (phase_ == Phase::kNeedsReset) throw_step_before_reset(Derived::kId);
      throw_step_after_done(Derived::kId);
    }
  }
  /// Counts the step against the time limit and assembles the result.
  StepResult finish_step(double reward, bool terminated) noexcept {
    ++elapsed_;
    const StepResult result{reward, terminated, elapsed_ >= max_steps_};
    if (result.done()) phase_ = Phase::kDone;
    return result;
  }

  std::array<double, kStateDim> state_{};
  std::array<double, kObsDim> obs_{};

 private:
  enum class Phase : unsigned char { kNeedsReset, kRunning, kDone };
  int max_steps_;
  int elapsed_ = 0;
  Phase phase_ = Phase::kNeedsReset;
};

/// A classic-control environment with `kNumActions` discrete actions. `Derived` implements
/// `StepResult step(int action) override` inline; the class is final, so a call through the
/// concrete type is a direct, inlinable call.
template <class Derived, int kStateDim, int kObsDim, int NumActions>
class DiscreteControlEnv : public ClassicControlEnv<Derived, kStateDim, kObsDim> {
 public:
  static constexpr int kNumActions = NumActions;

  [[nodiscard]] ActionType action_type() const noexcept final { return ActionType::kDiscrete; }
  [[nodiscard]] int num_actions() const noexcept final { return kNumActions; }
  [[nodiscard]] int action_dim() const noexcept final { return 0; }
  /// Empty: a discrete action is an index in [0, num_actions()).
  [[nodiscard]] std::span<const double> action_low() const noexcept final { return {}; }
  [[nodiscard]] std::span<const double> action_high() const noexcept final { return {}; }
  StepResult step(std::span<const double> /*action*/) final {
    throw_wrong_action_kind(Derived::kId, true);
  }
  using Env::step;

 protected:
  using ClassicControlEnv<Derived, kStateDim, kObsDim>::ClassicControlEnv;
  static void check_action(int action) {
    if (action < 0 || action >= kNumActions) [[unlikely]] {
      throw_discrete_action_out_of_range(Derived::kId, action, kNumActions);
    }
  }
};

/// A classic-control environment with one continuous action in [kActionLow, kActionHigh].
/// `Derived` implements `StepResult step_value(float action)`: the inline fast path, taking
/// the action already rounded to float32 (Gymnasium's Box is float32) and not yet clipped.
template <class Derived, int kStateDim, int kObsDim>
class ContinuousControlEnv : public ClassicControlEnv<Derived, kStateDim, kObsDim> {
 public:
  [[nodiscard]] ActionType action_type() const noexcept final { return ActionType::kContinuous; }
  [[nodiscard]] int num_actions() const noexcept final { return 0; }
  [[nodiscard]] int action_dim() const noexcept final { return 1; }
  [[nodiscard]] std::span<const double> action_low() const noexcept final {
    return Derived::kActionLowArray;
  }
  [[nodiscard]] std::span<const double> action_high() const noexcept final {
    return Derived::kActionHighArray;
  }
  StepResult step(int /*action*/) final { throw_wrong_action_kind(Derived::kId, false); }
  /// The action is rounded to float32 (the dtype of Gymnasium's action space and of the
  /// reference data), then clipped by the environment as Gymnasium does. NaN is rejected;
  /// ±infinity is clipped like any other out-of-range value.
  StepResult step(std::span<const double> action) final {
    if (action.size() != 1) [[unlikely]]
      throw_wrong_action_size(Derived::kId, action.size(), 1);
    if (std::isnan(action[0])) [[unlikely]]
      throw_nan_action(Derived::kId);
    return static_cast<Derived*>(this)->step_value(static_cast<float>(action[0]));
  }

 protected:
  using ClassicControlEnv<Derived, kStateDim, kObsDim>::ClassicControlEnv;
  static void check_action(float action) {
    if (std::isnan(action)) [[unlikely]]
      throw_nan_action(Derived::kId);
  }
};

}  // namespace spsarl::env::detail
