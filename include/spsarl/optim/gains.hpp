// SPSA gain sequences l_k (step size) and c_k (perturbation size).
//
// The paper (Sect. 2, Algorithm 1) writes l_k = l / (L + k)^alpha and c_k = c / k^gamma with k
// counted from 0 (c_0 = c / 0). experiments/METHOD.md#gain-sequences: Spall's (1998) form with
// the iteration shifted by one: l_k = l / (L + k + 1)^alpha, c_k = c / (k + 1)^gamma, k >= 0.
#pragma once

#include <cmath>
#include <cstdint>

namespace spsarl::optim {

/// Spall (1998), "Implementation of the simultaneous perturbation algorithm for stochastic
/// optimization", Sect. III: the asymptotically optimal decay rates are alpha = 1 and
/// gamma = 1/6, but the smallest rates that still satisfy the convergence conditions,
/// alpha = 0.602 and gamma = 0.101, do better over finite horizons.
inline constexpr double kSpallAlpha = 0.602;
inline constexpr double kSpallGamma = 0.101;
/// Spall's rule of thumb for the stability constant L ("A" in his notation): about 10% of the
/// number of iterations planned, so that early steps are not too large.
inline constexpr double kSpallStabilityFraction = 0.1;

/// Spall's suggested stability constant L for a run of `iterations` iterations.
inline double spall_stability_constant(std::int64_t iterations) noexcept {
  return kSpallStabilityFraction * static_cast<double>(iterations);
}

struct SpsaGains {
  double l;  ///< step-size scale (the paper's "learning rate", Table 1)
  double c;  ///< perturbation scale (Spall: about the standard deviation of the return noise)
  double L;  ///< stability constant (Spall's A)
  double alpha = kSpallAlpha;  ///< step-size decay rate
  double gamma = kSpallGamma;  ///< perturbation decay rate

  /// l_k = l / (L + k + 1)^alpha, k >= 0 (shifted as in experiments/METHOD.md#gain-sequences).
  [[nodiscard]] double l_k(std::int64_t k) const {
    return l / std::pow(L + static_cast<double>(k) + 1.0, alpha);
  }
  /// c_k = c / (k + 1)^gamma, k >= 0.
  [[nodiscard]] double c_k(std::int64_t k) const {
    return c / std::pow(static_cast<double>(k) + 1.0, gamma);
  }
};

}  // namespace spsarl::optim
