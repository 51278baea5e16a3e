// MountainCarContinuous-v0, following Gymnasium's
// gymnasium/envs/classic_control/continuous_mountain_car.py under NumPy 1.x promotion: the
// state is held in float32 between steps (Gymnasium stores np.float32 arrays), the arithmetic
// inside a step is float64. The reset state is float64 until the first step, as in Gymnasium.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <string_view>

#include "spsarl/env/classic_control.hpp"
#include "spsarl/env/mountain_valley.hpp"
#include "spsarl/env/numerics.hpp"
#include "spsarl/rng/keyed.hpp"

namespace spsarl::env {

/// A car in a valley with a continuous force in [-1, 1]; +100 on reaching 0.45, minus
/// 0.1·action² every step. State and observation: position, velocity.
class MountainCarContinuous final
    : public detail::ContinuousControlEnv<MountainCarContinuous, 2, 2>,
      public detail::MountainValley {
  using Base = detail::ContinuousControlEnv<MountainCarContinuous, 2, 2>;

 public:
  static constexpr std::string_view kId = "MountainCarContinuous-v0";
  static constexpr int kDefaultMaxEpisodeSteps = 999;

  static constexpr double kMinAction = -1.0;
  static constexpr double kMaxAction = 1.0;
  static constexpr double kGoalPosition = 0.45;
  static constexpr double kGoalVelocity = 0.0;
  static constexpr double kPower = 0.0015;
  static constexpr double kGoalReward = 100.0;

  static constexpr std::array<double, 1> kActionLowArray = {kMinAction};
  static constexpr std::array<double, 1> kActionHighArray = {kMaxAction};

  explicit MountainCarContinuous(const Options& options = {})
      : Base(detail::checked_max_episode_steps(kId, options, kDefaultMaxEpisodeSteps)) {}

  /// Position U(-0.6, -0.4) (float64 until the first step), velocity 0.
  std::span<const double> reset(std::uint64_t seed) override {
    state_ = reset_state(seed);
    start_episode();
    return obs_;
  }

  using Base::step;
  /// The fast path: one step with a float32 action (clipped here, as Gymnasium does).
  StepResult step_value(float action) {
    check_action(action);
    check_steppable();
    const double a = static_cast<double>(action);
    double position = state_[0];
    double velocity = state_[1];
    const double force = numerics::py_clip(a, kMinAction, kMaxAction);
    velocity += force * kPower - kGravity * std::cos(3 * position);
    if (velocity > kMaxSpeed) velocity = kMaxSpeed;
    if (velocity < -kMaxSpeed) velocity = -kMaxSpeed;
    position += velocity;
    if (position > kMaxPosition) position = kMaxPosition;
    if (position < kMinPosition) position = kMinPosition;
    if (position == kMinPosition && velocity < 0) velocity = 0.0;  // the left wall stops the car
    const bool terminated = position >= kGoalPosition && velocity >= kGoalVelocity;
    // Gymnasium charges the unclipped action.
    const double reward = (terminated ? kGoalReward : 0.0) - numerics::py_pow(a, 2.0) * 0.1;
    state_ = {numerics::round_f32(position), numerics::round_f32(velocity)};
    update_observation();
    return finish_step(reward, terminated);
  }

  void update_observation() noexcept {
    obs_[0] = numerics::round_f32(state_[0]);
    obs_[1] = numerics::round_f32(state_[1]);
  }
};

}  // namespace spsarl::env
