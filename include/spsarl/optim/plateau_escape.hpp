// Plateau escape for SPSA (experiments/METHOD.md#plateau-escape).
//
// On a plateau every perturbed return is the same (MountainCar: -200 for every episode that
// misses the goal), so F⁺ − F⁻ = 0 for every direction, the estimate g is exactly 0 and θ never
// moves: plain SPSA cannot leave. The rule enlarges the perturbation c_k geometrically once P
// consecutive iterations have had no difference at all, and shrinks it back one factor per
// iteration that has one. It is the SPSA counterpart of CMA-ES's flat-fitness rule (Hansen's
// reference code multiplies σ whenever the ranked fitness values are equal).
//
// Why this shape: the state is two integers updated from the returns every rank already holds,
// so the rule is deterministic, rank-count independent and resumable (the state travels in the
// checkpoint). A run that never has P flat iterations in a row keeps level 0, where the rule
// leaves c_k untouched bit for bit.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>

namespace spsarl::optim {

struct PlateauEscapeOptions {
  /// P: consecutive iterations with every direction's F⁺ − F⁻ exactly 0 before c_k grows;
  /// 0 disables the rule (the optimiser's default; the config's spsa.plateau_patience is 50).
  int patience = 0;
  double growth = 2.0;     ///< factor per level (> 1)
  double max_scale = 8.0;  ///< c_k is enlarged at most by this factor (>= 1)
};

/// What the rule remembers between iterations.
struct PlateauState {
  std::int64_t flat_streak = 0;  ///< consecutive iterations without any F⁺ − F⁻ difference
  int level = 0;                 ///< c_k is multiplied by growth^level
  friend bool operator==(const PlateauState&, const PlateauState&) = default;
};

class PlateauEscape {
 public:
  /// Throws std::invalid_argument for patience < 0, growth <= 1 or max_scale < 1 (or non-finite).
  explicit PlateauEscape(PlateauEscapeOptions options);

  [[nodiscard]] bool enabled() const noexcept { return options_.patience > 0; }
  [[nodiscard]] const PlateauEscapeOptions& options() const noexcept { return options_; }
  /// The largest level: growth^max_level <= max_scale.
  [[nodiscard]] int max_level() const noexcept { return max_level_; }

  /// growth^level by repeated multiplication (exact and host-independent); 1 at level 0.
  [[nodiscard]] double scale(const PlateauState& s) const noexcept;

  /// c_k as enlarged by the state: c_k itself, bit for bit, at level 0.
  [[nodiscard]] double perturbation(double c_k, const PlateauState& s) const noexcept;

  /// The state after an iteration with per-direction returns f_plus[j], f_minus[j]. Flat (all
  /// differences exactly 0): the streak grows, and from P on the level too (up to max_level).
  /// Otherwise the streak resets and the level drops by one. Disabled: always the zero state.
  [[nodiscard]] PlateauState next(const PlateauState& s, std::span<const double> f_plus,
                                  std::span<const double> f_minus) const;

  /// Checks a state read back from a checkpoint (std::invalid_argument names what is wrong).
  void check(const PlateauState& s) const;

 private:
  PlateauEscapeOptions options_;
  int max_level_ = 0;
};

/// The state as a checkpoint vector [flat_streak, level] (both exactly representable).
Eigen::VectorXd to_vector(const PlateauState& s);
/// The inverse of to_vector; std::invalid_argument unless it has 2 non-negative integral entries.
PlateauState plateau_state_from(const Eigen::VectorXd& v);

}  // namespace spsarl::optim
