// Action heads: greedy, softmax, Gaussian (paper Sect. 3.4) and the deterministic continuous head
// (experiments/METHOD.md#action-heads).
#include "spsarl/policy/head.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace spsarl::policy {

HeadKind parse_head_kind(std::string_view name) { return core::parse_enum<HeadKind>(name, "head"); }

std::string_view to_string(HeadKind kind) noexcept { return core::enum_name(kind); }

void check_head_env(HeadKind kind, const env::Env& env) {
  const bool discrete = env.action_type() == env::ActionType::kDiscrete;
  if (is_continuous(kind) && discrete) {
    throw std::invalid_argument("the " + std::string(to_string(kind)) +
                                " head needs a continuous action space, but " + std::string(env.id()) +
                                " is discrete (use greedy or softmax)");
  }
  if (!is_continuous(kind) && !discrete) {
    throw std::invalid_argument("the " + std::string(to_string(kind)) +
                                " head needs a discrete action space, but " + std::string(env.id()) +
                                " is continuous (use gaussian or deterministic)");
  }
}

int head_outputs(HeadKind kind, const env::Env& env) {
  check_head_env(kind, env);
  switch (kind) {
    case HeadKind::kGaussian: return 2 * env.action_dim();
    case HeadKind::kDeterministic: return env.action_dim();
    case HeadKind::kGreedy:
    case HeadKind::kSoftmax: break;
  }
  return env.num_actions();
}

int greedy_action(std::span<const double> y) noexcept {
  std::size_t best = 0;
  for (std::size_t i = 1; i < y.size(); ++i) {
    if (y[i] > y[best]) best = i;  // strict: ties keep the lowest index
  }
  return static_cast<int>(best);
}

void softmax_probabilities(std::span<const double> y, std::span<double> probabilities) noexcept {
  const double m = *std::max_element(y.begin(), y.end());
  double sum = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    probabilities[i] = std::exp(y[i] - m);
    sum += probabilities[i];
  }
  for (std::size_t i = 0; i < y.size(); ++i) probabilities[i] /= sum;
}

int softmax_action(std::span<const double> y, rng::Stream& stream) noexcept {
  const double m = *std::max_element(y.begin(), y.end());
  // The weights are kept on the stack for the usual few actions (one exp each); longer outputs
  // recompute them in the second pass. Both paths give the same bits.
  constexpr std::size_t kStack = 16;
  std::array<double, kStack> w{};
  const bool cached = y.size() <= kStack;
  double sum = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double e = std::exp(y[i] - m);
    if (cached) w[i] = e;
    sum += e;
  }
  // Inverse CDF on the unnormalised weights, which avoids n divisions.
  const double target = stream.uniform() * sum;
  double cumulative = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    cumulative += cached ? w[i] : std::exp(y[i] - m);
    if (target < cumulative) return static_cast<int>(i);
  }
  // Only reachable through rounding (target within an ulp of sum): take the last action with a
  // positive weight.
  for (std::size_t i = y.size(); i-- > 0;) {
    if (std::exp(y[i] - m) > 0.0) return static_cast<int>(i);
  }
  return static_cast<int>(y.size()) - 1;
}

double softplus(double x) noexcept { return std::log1p(std::exp(-std::abs(x))) + std::max(x, 0.0); }

GaussianParams gaussian_params(std::span<const double> y, int i) noexcept {
  const std::size_t n_a = y.size() / 2;
  const auto k = static_cast<std::size_t>(i);
  return {.mean = y[k], .sd = softplus(y[n_a + k])};
}

double gaussian_pdf(double a, double mean, double sd) noexcept {
  const double z = (a - mean) / sd;
  return std::exp(-0.5 * z * z) / (sd * std::sqrt(2.0 * std::numbers::pi));
}

double gaussian_cdf(double a, double mean, double sd) noexcept {
  return 0.5 * std::erfc(-(a - mean) / (sd * std::numbers::sqrt2));
}

void gaussian_action(std::span<const double> y, std::span<const double> low,
                     std::span<const double> high, rng::Stream& stream,
                     std::span<double> action) noexcept {
  for (std::size_t i = 0; i < action.size(); ++i) {
    const GaussianParams p = gaussian_params(y, static_cast<int>(i));
    const double a = p.mean + p.sd * stream.normal();
    action[i] = std::clamp(a, low[i], high[i]);
  }
}

void gaussian_mean_action(std::span<const double> y, std::span<const double> low,
                          std::span<const double> high, std::span<double> action) noexcept {
  for (std::size_t i = 0; i < action.size(); ++i)
    action[i] = std::clamp(gaussian_params(y, static_cast<int>(i)).mean, low[i], high[i]);
}

void deterministic_action(std::span<const double> y, std::span<const double> low,
                          std::span<const double> high, std::span<double> action) noexcept {
  // Clipping, not tanh: inside the bounds the action is y itself, the Gaussian head's mean, so the
  // two heads differ only by the sampling noise (experiments/METHOD.md#deterministic-head).
  for (std::size_t i = 0; i < action.size(); ++i) action[i] = std::clamp(y[i], low[i], high[i]);
}

}  // namespace spsarl::policy
