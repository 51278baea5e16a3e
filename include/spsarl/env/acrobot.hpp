// Acrobot-v1, following Gymnasium's gymnasium/envs/classic_control/acrobot.py (book dynamics,
// RK4 over one dt, no torque noise). Expressions keep Python's order and grouping, `**2` goes
// through glibc pow and cos(θ - π/2) is not rewritten as sin θ: the reference data are
// reproduced bit for bit only that way (tests/data/README.md).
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

/// Two-link underactuated pendulum; swing the tip above the bar. State θ1, θ2, dθ1, dθ2
/// (θ2 relative to link 1); observation cos θ1, sin θ1, cos θ2, sin θ2, dθ1, dθ2 (float32).
class Acrobot final : public detail::DiscreteControlEnv<Acrobot, 4, 6, 3> {
  using Base = detail::DiscreteControlEnv<Acrobot, 4, 6, 3>;

 public:
  static constexpr std::string_view kId = "Acrobot-v1";
  static constexpr int kDefaultMaxEpisodeSteps = 500;

  static constexpr double kDt = 0.2;
  static constexpr double kLinkLength1 = 1.0;
  static constexpr double kLinkLength2 = 1.0;
  static constexpr double kLinkMass1 = 1.0;
  static constexpr double kLinkMass2 = 1.0;
  static constexpr double kLinkComPos1 = 0.5;
  static constexpr double kLinkComPos2 = 0.5;
  static constexpr double kLinkMoi = 1.0;
  static constexpr double kGravity = 9.8;
  static constexpr double kMaxVel1 = 4 * std::numbers::pi;
  static constexpr double kMaxVel2 = 9 * std::numbers::pi;
  static constexpr std::array<double, 3> kAvailTorque = {-1.0, 0.0, 1.0};
  static constexpr double kResetLow = -0.1;
  static constexpr double kResetHigh = 0.1;

  /// Gymnasium's Box bounds, as the float32 values the Box holds.
  static constexpr std::array<double, 6> kObservationHigh = {
      1.0,
      1.0,
      1.0,
      1.0,
      static_cast<double>(static_cast<float>(kMaxVel1)),
      static_cast<double>(static_cast<float>(kMaxVel2))};
  static constexpr std::array<double, 6> kObservationLow = {
      -1.0, -1.0, -1.0, -1.0, -kObservationHigh[4], -kObservationHigh[5]};
  static constexpr std::array<int, 4> kPositionIndices = {0, 1, 2, 3};

  explicit Acrobot(const Options& options = {})
      : Base(detail::checked_max_episode_steps(kId, options, kDefaultMaxEpisodeSteps)) {}

  /// U(-0.1, 0.1)^4, rounded to float32 as Gymnasium's `.astype(np.float32)` does.
  std::span<const double> reset(std::uint64_t seed) override {
    rng::Stream stream(seed, rng::Purpose::kEnvInternal);
    for (double& s : state_) s = numerics::round_f32(stream.uniform(kResetLow, kResetHigh));
    start_episode();
    return obs_;
  }

  using Base::step;
  StepResult step(int action) override {
    check_action(action);
    check_steppable();
    const std::array<double, 5> y0 = {state_[0], state_[1], state_[2], state_[3],
                                      kAvailTorque[static_cast<std::size_t>(action)]};
    // rk4(derivs, y0, [0, dt]) of acrobot.py, one interval.
    constexpr double dt = kDt - 0.0;
    constexpr double dt2 = dt / 2.0;
    constexpr double dt6 = dt / 6.0;
    const std::array<double, 5> k1 = dsdt(y0);
    const std::array<double, 5> k2 = dsdt(axpy(y0, dt2, k1));
    const std::array<double, 5> k3 = dsdt(axpy(y0, dt2, k2));
    const std::array<double, 5> k4 = dsdt(axpy(y0, dt, k3));
    for (int i = 0; i < 4; ++i) {
      const auto j = static_cast<std::size_t>(i);
      state_[j] = y0[j] + dt6 * (((k1[j] + 2 * k2[j]) + 2 * k3[j]) + k4[j]);
    }
    state_[0] = wrap(state_[0]);
    state_[1] = wrap(state_[1]);
    state_[2] = numerics::py_clip(state_[2], -kMaxVel1, kMaxVel1);
    state_[3] = numerics::py_clip(state_[3], -kMaxVel2, kMaxVel2);
    const double cos0 = std::cos(state_[0]);
    const bool terminated = -cos0 - std::cos(state_[1] + state_[0]) > 1.0;
    set_observation(cos0);
    return finish_step(terminated ? 0.0 : -1.0, terminated);
  }

  /// Recomputes the observation from the state (used by reset and set_state).
  void update_observation() noexcept { set_observation(std::cos(state_[0])); }

 private:
  void set_observation(double cos0) noexcept {
    obs_[0] = numerics::round_f32(cos0);
    obs_[1] = numerics::round_f32(std::sin(state_[0]));
    obs_[2] = numerics::round_f32(std::cos(state_[1]));
    obs_[3] = numerics::round_f32(std::sin(state_[1]));
    obs_[4] = numerics::round_f32(state_[2]);
    obs_[5] = numerics::round_f32(state_[3]);
  }

  static std::array<double, 5> axpy(const std::array<double, 5>& y, double a,
                                    const std::array<double, 5>& k) noexcept {
    return {y[0] + a * k[0], y[1] + a * k[1], y[2] + a * k[2], y[3] + a * k[3], y[4] + a * k[4]};
  }

  /// wrap(x, -π, π) of acrobot.py: a loop, not fmod, so multiple wraps round as in Python.
  /// Python's loop never ends for ±inf or for |x| so large that x - 2π == x, and takes |x|/2π
  /// rounds before that. A step moves an angle by at most dt·9π, so only set_state with a
  /// hand-made state (a corrupt `spsarl gym-check` CSV: found by tests/fuzz/fuzz_gym_csv) gets
  /// more than kMaxWrapTurns turns out; such an angle is reduced with fmod (exact) first, and an
  /// infinite one becomes NaN, so the loop never runs long.
  static double wrap(double x) noexcept {
    constexpr double m = -std::numbers::pi;
    constexpr double big_m = std::numbers::pi;
    constexpr double diff = big_m - m;
    constexpr double kMaxWrapTurns = 1e3;
    if (std::fabs(x) > kMaxWrapTurns * diff) {
      x = std::isinf(x) ? std::numeric_limits<double>::quiet_NaN() : std::fmod(x, diff);
    }
    while (x > big_m) x = x - diff;
    while (x < m) x = x + diff;
    return x;
  }

  /// _dsdt of acrobot.py ("book" dynamics), term by term in Python's evaluation order.
  static std::array<double, 5> dsdt(const std::array<double, 5>& s) noexcept {
    constexpr double m1 = kLinkMass1;
    constexpr double m2 = kLinkMass2;
    constexpr double l1 = kLinkLength1;
    constexpr double lc1 = kLinkComPos1;
    constexpr double lc2 = kLinkComPos2;
    constexpr double i1 = kLinkMoi;
    constexpr double i2 = kLinkMoi;
    constexpr double g = kGravity;
    // Squares of these constants are exact, so pow and x * x agree on them.
    constexpr double lc1_sq = lc1 * lc1;
    constexpr double lc2_sq = lc2 * lc2;
    constexpr double l1_sq = l1 * l1;
    constexpr double pi = std::numbers::pi;
    const double a = s[4];
    const double theta1 = s[0];
    const double theta2 = s[1];
    const double dtheta1 = s[2];
    const double dtheta2 = s[3];
    const double cos_theta2 = std::cos(theta2);
    const double sin_theta2 = std::sin(theta2);
    const double d1 = m1 * lc1_sq + m2 * (l1_sq + lc2_sq + 2 * l1 * lc2 * cos_theta2) + i1 + i2;
    const double d2 = m2 * (lc2_sq + l1 * lc2 * cos_theta2) + i2;
    const double phi2 = m2 * lc2 * g * std::cos(theta1 + theta2 - pi / 2.0);
    const double phi1 = -m2 * l1 * lc2 * numerics::py_square(dtheta2) * sin_theta2 -
                        2 * m2 * l1 * lc2 * dtheta2 * dtheta1 * sin_theta2 +
                        (m1 * lc1 + m2 * l1) * g * std::cos(theta1 - pi / 2) + phi2;
    const double ddtheta2 =
        (a + d2 / d1 * phi1 - m2 * l1 * lc2 * numerics::py_square(dtheta1) * sin_theta2 - phi2) /
        (m2 * lc2_sq + i2 - numerics::py_square(d2) / d1);
    const double ddtheta1 = -(d2 * ddtheta2 + phi1) / d1;
    return {dtheta1, dtheta2, ddtheta1, ddtheta2, 0.0};
  }
};

}  // namespace spsarl::env
