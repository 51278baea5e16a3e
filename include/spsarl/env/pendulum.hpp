// Pendulum-v1, following Gymnasium's gymnasium/envs/classic_control/pendulum.py (g = 10) under
// NumPy 1.x promotion: the float32 torque enters 3·u and 0.001·u² as float64. θ is not wrapped
// in the state (only inside the cost), exactly as in Gymnasium.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string_view>

#include "spsarl/env/classic_control.hpp"
#include "spsarl/env/numerics.hpp"
#include "spsarl/rng/keyed.hpp"

namespace spsarl::env {

/// An inverted pendulum swing-up with torque in [-2, 2]. State θ, θ̇ (float64); observation
/// cos θ, sin θ, θ̇ (float32). Never terminates; only the time limit ends an episode.
class Pendulum final : public detail::ContinuousControlEnv<Pendulum, 2, 3> {
  using Base = detail::ContinuousControlEnv<Pendulum, 2, 3>;

 public:
  static constexpr std::string_view kId = "Pendulum-v1";
  static constexpr int kDefaultMaxEpisodeSteps = 200;

  static constexpr double kMaxSpeed = 8;
  static constexpr double kMaxTorque = 2.0;
  static constexpr double kDt = 0.05;
  static constexpr double kGravity = 10.0;
  static constexpr double kMass = 1.0;
  static constexpr double kLength = 1.0;
  static constexpr double kResetThetaHigh = std::numbers::pi;
  static constexpr double kResetThetaDotHigh = 1.0;

  static constexpr std::array<double, 1> kActionLowArray = {-kMaxTorque};
  static constexpr std::array<double, 1> kActionHighArray = {kMaxTorque};
  static constexpr std::array<double, 3> kObservationLow = {-1.0, -1.0, -kMaxSpeed};
  static constexpr std::array<double, 3> kObservationHigh = {1.0, 1.0, kMaxSpeed};
  static constexpr std::array<int, 2> kPositionIndices = {0, 1};

  explicit Pendulum(const Options& options = {})
      : Base(detail::checked_max_episode_steps(kId, options, kDefaultMaxEpisodeSteps)) {}

  /// θ U(-π, π), θ̇ U(-1, 1) (float64), drawn in that order.
  std::span<const double> reset(std::uint64_t seed) override {
    rng::Stream stream(seed, rng::Purpose::kEnvInternal);
    const double theta = stream.uniform(-kResetThetaHigh, kResetThetaHigh);
    const double theta_dot = stream.uniform(-kResetThetaDotHigh, kResetThetaDotHigh);
    state_ = {theta, theta_dot};
    start_episode();
    return obs_;
  }

  using Base::step;
  /// The fast path: one step with a float32 torque (clipped in float32 here, as np.clip does
  /// on Gymnasium's float32 array; the bounds ±2 are exact in float32).
  StepResult step_value(float action) {
    check_action(action);
    check_steppable();
    const double th = state_[0];
    const double thdot = state_[1];
    constexpr double g = kGravity;
    constexpr double m = kMass;
    constexpr double l = kLength;
    constexpr double dt = kDt;
    const double u = numerics::py_clip(static_cast<double>(action), -kMaxTorque, kMaxTorque);
    const double costs = numerics::py_square(angle_normalize(th)) +
                         0.1 * numerics::py_square(thdot) + 0.001 * numerics::py_square(u);
    double newthdot = thdot + (3 * g / (2 * l) * std::sin(th) + 3.0 / (m * (l * l)) * u) * dt;
    newthdot = numerics::py_clip(newthdot, -kMaxSpeed, kMaxSpeed);
    const double newth = th + newthdot * dt;
    state_ = {newth, newthdot};
    update_observation();
    return finish_step(-costs, false);
  }

  void update_observation() noexcept {
    obs_[0] = numerics::round_f32(std::cos(state_[0]));
    obs_[1] = numerics::round_f32(std::sin(state_[0]));
    obs_[2] = numerics::round_f32(state_[1]);
  }

 private:
  /// ((x + π) % 2π) - π with Python's (NumPy's) floored modulo.
  static double angle_normalize(double x) noexcept {
    constexpr double b = 2 * std::numbers::pi;
    const double a = x + std::numbers::pi;
    double mod = std::fmod(a, b);
    if (mod != 0.0) {
      if ((b < 0) != (mod < 0)) mod += b;
    } else {
      mod = std::copysign(0.0, b);
    }
    return mod - std::numbers::pi;
  }
};

}  // namespace spsarl::env
