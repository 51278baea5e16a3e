// Evaluation statistics in a fixed order of operations (episode order, then sorted order).
#include "spsarl/core/return_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace spsarl {

double interquartile_mean(std::span<const double> x) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (x.empty() || std::any_of(x.begin(), x.end(), [](double v) { return std::isnan(v); })) return kNaN;
  std::vector<double> sorted(x.begin(), x.end());
  std::sort(sorted.begin(), sorted.end());
  const std::size_t cut = sorted.size() / 4;
  double sum = 0.0;
  for (std::size_t i = cut; i < sorted.size() - cut; ++i) sum += sorted[i];
  return sum / static_cast<double>(sorted.size() - 2 * cut);
}

ReturnStats summarize_returns(std::span<const double> returns, std::span<const std::int64_t> lengths) {
  if (returns.empty() || returns.size() != lengths.size())
    throw std::invalid_argument("summarize_returns: need as many lengths as returns, at least one");
  ReturnStats s;
  s.episodes = static_cast<std::int64_t>(returns.size());
  const auto k = static_cast<double>(returns.size());
  double sum = 0.0;
  for (const double r : returns) sum += r;
  s.mean = sum / k;
  double squares = 0.0;  // two passes: the textbook-stable form
  for (const double r : returns) squares += (r - s.mean) * (r - s.mean);
  s.std = returns.size() > 1 ? std::sqrt(squares / (k - 1.0)) : 0.0;
  if (std::isnan(s.mean)) s.std = s.mean;
  const bool any_nan = std::any_of(returns.begin(), returns.end(), [](double v) { return std::isnan(v); });
  const auto [lo, hi] = std::minmax_element(returns.begin(), returns.end());
  s.min = any_nan ? std::numeric_limits<double>::quiet_NaN() : *lo;
  s.max = any_nan ? std::numeric_limits<double>::quiet_NaN() : *hi;
  s.iqm = interquartile_mean(returns);
  for (const std::int64_t n : lengths) s.steps += n;
  s.mean_length = static_cast<double>(s.steps) / k;
  return s;
}

}  // namespace spsarl
