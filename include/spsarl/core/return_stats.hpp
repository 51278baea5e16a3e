// Summary statistics of evaluation episodes (`spsarl evaluate`): mean, sd, extremes and the
// interquartile mean, each a pure function of the returns in episode order, so the figures are
// bit-identical whoever ran which episode (experiments/METHOD.md#evaluating-a-trained-policy).
#pragma once

#include <cstdint>
#include <span>

namespace spsarl {

struct ReturnStats {
  std::int64_t episodes = 0;
  std::int64_t steps = 0;     ///< environment steps of all episodes
  double mean = 0.0;          ///< of the returns, summed in episode order
  double std = 0.0;           ///< sample standard deviation (K − 1 in the denominator; 0 for K = 1)
  double min = 0.0, max = 0.0;
  double iqm = 0.0;           ///< interquartile_mean of the returns
  double mean_length = 0.0;   ///< steps / episodes
};

/// The mean of the middle of the sorted values: floor(K/4) values are cut from each end and
/// the K − 2·floor(K/4) left are averaged (scipy.stats.trim_mean(x, 0.25), which rliable's IQM
/// uses). K = 5: the middle 3; K = 1..3: all of them. NaN if any value is NaN or x is empty.
[[nodiscard]] double interquartile_mean(std::span<const double> x);

/// Every statistic of `returns` and `lengths` (the same size, K ≥ 1). A NaN return (a diverged
/// episode) makes mean, std, min, max and iqm NaN.
[[nodiscard]] ReturnStats summarize_returns(std::span<const double> returns, std::span<const std::int64_t> lengths);

}  // namespace spsarl
