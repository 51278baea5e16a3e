// CartPole-v1, following Gymnasium's gymnasium/envs/classic_control/cartpole.py (Euler
// integrator, reward 1 per step including the terminal one). Squares are np.square, i.e. x * x.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string_view>

#include "spsarl/env/classic_control.hpp"
#include "spsarl/env/numerics.hpp"
#include "spsarl/rng/keyed.hpp"

namespace spsarl::env {

/// A pole on a cart pushed left (0) or right (1). State x, ẋ, θ, θ̇ (float64); observation the
/// state rounded to float32.
class CartPole final : public detail::DiscreteControlEnv<CartPole, 4, 4, 2> {
  using Base = detail::DiscreteControlEnv<CartPole, 4, 4, 2>;

 public:
  static constexpr std::string_view kId = "CartPole-v1";
  static constexpr int kDefaultMaxEpisodeSteps = 500;

  static constexpr double kGravity = 9.8;
  static constexpr double kMassCart = 1.0;
  static constexpr double kMassPole = 0.1;
  static constexpr double kTotalMass = kMassPole + kMassCart;
  static constexpr double kLength = 0.5;  ///< half the pole's length
  static constexpr double kPoleMassLength = kMassPole * kLength;
  static constexpr double kForceMag = 10.0;
  static constexpr double kTau = 0.02;
  static constexpr double kThetaThresholdRadians = 12 * 2 * std::numbers::pi / 360;
  static constexpr double kXThreshold = 2.4;
  static constexpr double kResetLow = -0.05;
  static constexpr double kResetHigh = 0.05;

  static constexpr double kInf = std::numeric_limits<double>::infinity();
  static constexpr std::array<double, 4> kObservationHigh = {
      static_cast<double>(static_cast<float>(kXThreshold * 2)), kInf,
      static_cast<double>(static_cast<float>(kThetaThresholdRadians * 2)), kInf};
  static constexpr std::array<double, 4> kObservationLow = {-kObservationHigh[0], -kInf,
                                                            -kObservationHigh[2], -kInf};
  static constexpr std::array<int, 2> kPositionIndices = {0, 2};

  explicit CartPole(const Options& options = {})
      : Base(detail::checked_max_episode_steps(kId, options, kDefaultMaxEpisodeSteps)) {}

  /// U(-0.05, 0.05)^4 (float64).
  std::span<const double> reset(std::uint64_t seed) override {
    rng::Stream stream(seed, rng::Purpose::kEnvInternal);
    for (double& s : state_) s = stream.uniform(kResetLow, kResetHigh);
    start_episode();
    return obs_;
  }

  using Base::step;
  StepResult step(int action) override {
    check_action(action);
    check_steppable();
    double x = state_[0];
    double x_dot = state_[1];
    double theta = state_[2];
    double theta_dot = state_[3];
    const double force = action == 1 ? kForceMag : -kForceMag;
    const double costheta = std::cos(theta);
    const double sintheta = std::sin(theta);
    const double temp = (force + kPoleMassLength * (theta_dot * theta_dot) * sintheta) / kTotalMass;
    const double thetaacc =
        (kGravity * sintheta - costheta * temp) /
        (kLength * (4.0 / 3.0 - kMassPole * (costheta * costheta) / kTotalMass));
    const double xacc = temp - kPoleMassLength * thetaacc * costheta / kTotalMass;
    x = x + kTau * x_dot;
    x_dot = x_dot + kTau * xacc;
    theta = theta + kTau * theta_dot;
    theta_dot = theta_dot + kTau * thetaacc;
    state_ = {x, x_dot, theta, theta_dot};
    const bool terminated = x < -kXThreshold || x > kXThreshold ||
                            theta < -kThetaThresholdRadians || theta > kThetaThresholdRadians;
    update_observation();
    return finish_step(1.0, terminated);
  }

  void update_observation() noexcept {
    for (std::size_t i = 0; i < 4; ++i) obs_[i] = numerics::round_f32(state_[i]);
  }
};

}  // namespace spsarl::env
