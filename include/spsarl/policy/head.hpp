// The action heads that turn the ESN output y_t into an action (paper section 3): deterministic
// greedy (argmax), stochastic softmax, Gaussian for continuous actions, and (beyond the paper) the
// deterministic continuous head, the clipped mean with no sampling.
#pragma once

#include "spsarl/core/enum_names.hpp"
#include "spsarl/env/env.hpp"
#include "spsarl/rng/keyed.hpp"

#include <span>
#include <string_view>

namespace spsarl::policy {

enum class HeadKind { kGreedy, kSoftmax, kGaussian, kDeterministic };

/// The config's names (`policy.head`).
inline constexpr core::EnumNames<HeadKind, 4> kHeadNames{{{"greedy", HeadKind::kGreedy},
                                                          {"softmax", HeadKind::kSoftmax},
                                                          {"gaussian", HeadKind::kGaussian},
                                                          {"deterministic", HeadKind::kDeterministic}}};
[[nodiscard]] constexpr const auto& enum_names(HeadKind) noexcept { return kHeadNames; }

/// A name of kHeadNames, exactly; std::invalid_argument listing them otherwise.
[[nodiscard]] HeadKind parse_head_kind(std::string_view name);
/// True for the heads of continuous action spaces: gaussian and deterministic.
[[nodiscard]] constexpr bool is_continuous(HeadKind kind) noexcept {
  return kind == HeadKind::kGaussian || kind == HeadKind::kDeterministic;
}
/// The inverse of parse_head_kind.
[[nodiscard]] std::string_view to_string(HeadKind kind) noexcept;

/// Throws std::invalid_argument unless `kind` fits `env`: greedy and softmax need a discrete
/// environment, gaussian and deterministic a continuous one.
void check_head_env(HeadKind kind, const env::Env& env);

/// Number of ESN outputs the head needs: num_actions for greedy and softmax, 2 * action_dim for
/// gaussian (means, then the pre-softplus standard deviations), action_dim for deterministic (the
/// means only). Checks the match first.
[[nodiscard]] int head_outputs(HeadKind kind, const env::Env& env);

/// Index of the largest output; ties go to the lowest index. y must be non-empty.
[[nodiscard]] int greedy_action(std::span<const double> y) noexcept;

/// softmax(y) into `probabilities` (same size as y), computed stably (the max is subtracted).
void softmax_probabilities(std::span<const double> y, std::span<double> probabilities) noexcept;

/// A sample of softmax(y), by inverting the cumulative distribution at one stream.uniform().
/// Allocates nothing.
[[nodiscard]] int softmax_action(std::span<const double> y, rng::Stream& stream) noexcept;

/// log(1 + e^x) without overflow: log1p(exp(-|x|)) + max(x, 0).
[[nodiscard]] double softplus(double x) noexcept;

/// The Gaussian head's parameters for action dimension i of n_a = y.size() / 2:
/// mean = y[i], sd = softplus(y[n_a + i]). No softmax is applied first (the authors' code did,
/// by mistake; experiments/METHOD.md#gaussian-head).
struct GaussianParams {
  double mean = 0.0;
  double sd = 0.0;
};
[[nodiscard]] GaussianParams gaussian_params(std::span<const double> y, int i) noexcept;

/// Density of N(mean, sd^2) at a (of the unclipped sample; clipping moves the tails onto the
/// bounds, see gaussian_cdf). sd must be > 0.
[[nodiscard]] double gaussian_pdf(double a, double mean, double sd) noexcept;
/// P(N(mean, sd^2) <= a): gaussian_cdf(low) and 1 - gaussian_cdf(high) are the probability masses
/// the clipping puts on the action bounds.
[[nodiscard]] double gaussian_cdf(double a, double mean, double sd) noexcept;

/// Samples the Gaussian head: action[i] = clip(mean_i + sd_i * stream.normal(), low[i], high[i])
/// for i < action.size(); y has 2 * action.size() entries.
void gaussian_action(std::span<const double> y, std::span<const double> low,
                     std::span<const double> high, rng::Stream& stream,
                     std::span<double> action) noexcept;

/// The Gaussian head's mean action, clipped: action[i] = clip(mean_i, low[i], high[i]) (what
/// `spsarl evaluate --mode mean` plays instead of a sample).
void gaussian_mean_action(std::span<const double> y, std::span<const double> low,
                          std::span<const double> high, std::span<double> action) noexcept;

/// The deterministic continuous head: action[i] = clip(y[i], low[i], high[i]) for
/// i < action.size(), the policy of evolution strategies and ARS
/// (experiments/METHOD.md#deterministic-head). Draws nothing, so every episode of a θ differs only
/// by its start state.
void deterministic_action(std::span<const double> y, std::span<const double> low,
                          std::span<const double> high, std::span<double> action) noexcept;

}  // namespace spsarl::policy
