// MountainCar-v0, following Gymnasium's gymnasium/envs/classic_control/mountain_car.py.
// The state is float64 (as in Gymnasium); the observation is its float32 rounding.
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

/// A car in a valley; push left (0), nothing (1) or right (2) to reach the flag at 0.5.
/// State and observation: position, velocity.
class MountainCar final : public detail::DiscreteControlEnv<MountainCar, 2, 2, 3>,
                          public detail::MountainValley {
  using Base = detail::DiscreteControlEnv<MountainCar, 2, 2, 3>;

 public:
  static constexpr std::string_view kId = "MountainCar-v0";
  static constexpr int kDefaultMaxEpisodeSteps = 200;

  static constexpr double kGoalPosition = 0.5;
  static constexpr double kGoalVelocity = 0.0;
  static constexpr double kForce = 0.001;

  explicit MountainCar(const Options& options = {})
      : Base(detail::checked_max_episode_steps(kId, options, kDefaultMaxEpisodeSteps)) {}

  /// Position U(-0.6, -0.4) (float64, not rounded), velocity 0.
  std::span<const double> reset(std::uint64_t seed) override {
    state_ = reset_state(seed);
    start_episode();
    return obs_;
  }

  using Base::step;
  StepResult step(int action) override {
    check_action(action);
    check_steppable();
    double position = state_[0];
    double velocity = state_[1];
    velocity += static_cast<double>(action - 1) * kForce + std::cos(3 * position) * (-kGravity);
    velocity = numerics::py_clip(velocity, -kMaxSpeed, kMaxSpeed);
    position += velocity;
    position = numerics::py_clip(position, kMinPosition, kMaxPosition);
    if (position == kMinPosition && velocity < 0) velocity = 0.0;  // the left wall stops the car
    const bool terminated = position >= kGoalPosition && velocity >= kGoalVelocity;
    state_ = {position, velocity};
    update_observation();
    return finish_step(-1.0, terminated);
  }

  void update_observation() noexcept {
    obs_[0] = numerics::round_f32(state_[0]);
    obs_[1] = numerics::round_f32(state_[1]);
  }
};

}  // namespace spsarl::env
