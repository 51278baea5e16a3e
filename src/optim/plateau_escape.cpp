// The plateau-escape rule: c_k grows while SPSA sees no difference, shrinks once it does.
#include "spsarl/optim/plateau_escape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace spsarl::optim {

PlateauEscape::PlateauEscape(PlateauEscapeOptions options) : options_(options) {
  auto fail = [](const char* what, double v, const char* need) {
    std::ostringstream os;
    os << "SPSA plateau escape: " << what << " = " << v << " is invalid: it must be " << need;
    throw std::invalid_argument(os.str());
  };
  if (options_.patience < 0) fail("patience", options_.patience, ">= 0 (0 disables the rule)");
  if (!std::isfinite(options_.growth) || !(options_.growth > 1.0))
    fail("growth", options_.growth, "finite and > 1");
  if (!std::isfinite(options_.max_scale) || !(options_.max_scale >= 1.0))
    fail("max_scale", options_.max_scale, "finite and >= 1");
  // The same repeated product as scale(), so the cap is exact: growth^max_level <= max_scale.
  double s = 1.0;
  while (s * options_.growth <= options_.max_scale) {
    s *= options_.growth;
    ++max_level_;
  }
}

double PlateauEscape::scale(const PlateauState& s) const noexcept {
  double out = 1.0;
  for (int i = 0; i < s.level; ++i) out *= options_.growth;
  return out;
}

double PlateauEscape::perturbation(double c_k, const PlateauState& s) const noexcept {
  // Level 0 returns c_k itself: a run that never plateaus is bit-identical to one without the rule.
  return s.level == 0 ? c_k : c_k * scale(s);
}

PlateauState PlateauEscape::next(const PlateauState& s, std::span<const double> f_plus,
                                 std::span<const double> f_minus) const {
  if (!enabled()) return PlateauState{};
  if (f_plus.size() != f_minus.size())
    throw std::invalid_argument("SPSA plateau escape: " + std::to_string(f_plus.size()) +
                                " plus and " + std::to_string(f_minus.size()) + " minus returns");
  bool flat = true;
  for (std::size_t j = 0; j < f_plus.size(); ++j) flat = flat && f_plus[j] == f_minus[j];
  PlateauState out = s;
  if (flat) {
    ++out.flat_streak;
    // From the P-th flat iteration on, every further flat one enlarges c_k once more.
    if (out.flat_streak >= options_.patience) out.level = std::min(out.level + 1, max_level_);
  } else {
    // A difference: the estimate is informative again, so c_k returns towards the schedule.
    out.flat_streak = 0;
    out.level = std::max(out.level - 1, 0);
  }
  return out;
}

void PlateauEscape::check(const PlateauState& s) const {
  if (s.flat_streak < 0 || s.level < 0 || s.level > max_level_)
    throw std::invalid_argument("SPSA plateau escape state (flat streak " +
                                std::to_string(s.flat_streak) + ", level " +
                                std::to_string(s.level) + ") is outside [0, " +
                                std::to_string(max_level_) + "] levels for this config");
}

Eigen::VectorXd to_vector(const PlateauState& s) {
  Eigen::VectorXd v(2);
  v << static_cast<double>(s.flat_streak), static_cast<double>(s.level);
  return v;
}

PlateauState plateau_state_from(const Eigen::VectorXd& v) {
  // 2^53: every integer up to it is exact in a double, far beyond any iteration count.
  constexpr double kMaxExact = 9007199254740992.0;
  const auto integral = [&](double x, double hi) {
    return std::isfinite(x) && x >= 0 && x <= hi && x == std::floor(x);
  };
  if (v.size() != 2 || !integral(v[0], kMaxExact) ||
      !integral(v[1], std::numeric_limits<int>::max()))
    throw std::invalid_argument(
        "SPSA plateau escape state must be 2 non-negative integers [flat_streak, level]");
  return PlateauState{.flat_streak = static_cast<std::int64_t>(v[0]),
                      .level = static_cast<int>(v[1])};
}

}  // namespace spsarl::optim
