// What MountainCar-v0 and MountainCarContinuous-v0 share: the valley (position and speed
// bounds, the float32 observation Box) and the reset distribution, from Gymnasium's
// mountain_car.py and continuous_mountain_car.py, which define them identically.
#pragma once

#include <array>
#include <cstdint>

#include "spsarl/rng/keyed.hpp"

namespace spsarl::env::detail {

struct MountainValley {
  static constexpr double kMinPosition = -1.2;
  static constexpr double kMaxPosition = 0.6;
  static constexpr double kMaxSpeed = 0.07;
  static constexpr double kGravity = 0.0025;
  static constexpr double kResetLow = -0.6;
  static constexpr double kResetHigh = -0.4;

  /// Gymnasium's Box bounds, as the float32 values the Box holds.
  static constexpr std::array<double, 2> kObservationLow = {
      static_cast<double>(static_cast<float>(kMinPosition)),
      static_cast<double>(static_cast<float>(-kMaxSpeed))};
  static constexpr std::array<double, 2> kObservationHigh = {
      static_cast<double>(static_cast<float>(kMaxPosition)),
      static_cast<double>(static_cast<float>(kMaxSpeed))};
  /// Partially observable view: position only (experiments/METHOD.md#partially-observable-views).
  static constexpr std::array<int, 1> kPositionIndices = {0};

  /// The reset state: position U(-0.6, -0.4) in float64, velocity 0.
  static std::array<double, 2> reset_state(std::uint64_t seed) noexcept {
    rng::Stream stream(seed, rng::Purpose::kEnvInternal);
    return {stream.uniform(kResetLow, kResetHigh), 0.0};
  }
};

}  // namespace spsarl::env::detail
