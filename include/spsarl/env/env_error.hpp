// Errors and warnings about an environment's own behaviour, with the context a user needs to
// find the bug in their code: the env id, where in the episode (the reset, or step N), and the
// episode's reset seed.
//
// The callers that step environments (the rollout, the baselines' loops, check-env) route every
// reset and step through these: an exception thrown by the environment is rethrown as an
// EnvError with that context, and every observation goes through an ObservationCheck. A NaN or
// infinite observation is an EnvError (it would otherwise reach the ESN and be reported as a
// diverged policy); a finite one outside the declared bounds is a warning, printed once per
// process and kind, which changes nothing else.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

#include "spsarl/env/env.hpp"

namespace spsarl::env {

/// An error of the environment itself (its code or its spec), not of the policy or the config.
class EnvError : public std::runtime_error {
 public:
  /// `step` 0 is the reset; `what` is the problem, without the context.
  EnvError(std::string_view id, int step, std::uint64_t seed, std::string_view what);
  [[nodiscard]] const std::string& env_id() const noexcept { return id_; }
  [[nodiscard]] int step() const noexcept { return step_; }
  [[nodiscard]] std::uint64_t seed() const noexcept { return seed_; }

 private:
  std::string id_;
  int step_;
  std::uint64_t seed_;
};

/// "reset" for step 0, else "step N": where in an episode something happened.
[[nodiscard]] std::string episode_point(int step);

/// Call inside a `catch (...)` around env.reset / env.step: rethrows the exception in flight as
/// an EnvError with `env`'s id, `step` (0: the reset) and `seed` (an EnvError passes unchanged).
[[noreturn]] void rethrow_as_env_error(const Env& env, int step, std::uint64_t seed);

/// The kinds of once-per-process warning about an environment.
enum class EnvWarning { kObservationOutOfBounds };

/// Where warnings go (default: a line on stderr, "spsarl: warning: ..."). Returns the previous
/// handler; nullptr restores the default. A warning allocates nothing (the message is formatted
/// into a fixed buffer), so it cannot break the rollout's no-allocation guarantee.
using WarningHandler = void (*)(std::string_view message);
WarningHandler set_warning_handler(WarningHandler handler) noexcept;
/// Re-arms the once-per-process warnings (tests).
void reset_warnings() noexcept;

/// Checks the observations of one environment: every component finite, and inside the
/// observation bounds. Holds spans over the environment's bounds, so it lives no longer than
/// the environment. operator() allocates nothing and is a few compares per component.
class ObservationCheck {
 public:
  explicit ObservationCheck(const Env& env) noexcept
      : env_(&env), low_(env.observation_low()), high_(env.observation_high()) {}

  /// `obs` after the reset (step 0) or step `step` of the episode of `seed`. Throws EnvError
  /// for a wrong size or a NaN/infinite component; warns (once) for one outside the bounds.
  void operator()(std::span<const double> obs, int step, std::uint64_t seed) const {
    bool ok = obs.size() == low_.size();
    if (ok) {
      constexpr double kMax = std::numeric_limits<double>::max();
      for (std::size_t i = 0; i < obs.size(); ++i) {
        const double v = obs[i];
        // Bitwise on purpose: one branch-free pass over the vector, the slow path taken once after it.
        ok &= static_cast<bool>(static_cast<int>(v >= low_[i]) & static_cast<int>(v <= high_[i]) &
                                static_cast<int>(std::abs(v) <= kMax));
      }
    }
    if (!ok) [[unlikely]]
      report(obs, step, seed);
  }

 private:
  void report(std::span<const double> obs, int step, std::uint64_t seed) const;

  const Env* env_;
  std::span<const double> low_;
  std::span<const double> high_;
};

/// The shortest text that reads back as `v` ("nan", "inf", "1.5"): values in env messages.
[[nodiscard]] std::string round_trip_text(double v);

}  // namespace spsarl::env
