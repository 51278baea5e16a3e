// The episode rollout: filter → ESN → head → env, with fixed-size buffers and no allocation.
#include "spsarl/policy/rollout.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace spsarl::policy {

EsnConfig esn_config_for(const env::Env& env, const env::ObservationFilter& filter, HeadKind head,
                         EsnConfig base) {
  base.n_inputs = filter.output_dim();
  base.n_outputs = head_outputs(head, env);
  return base;
}

EsnPolicy::EsnPolicy(const EsnConfig& config, HeadKind head) : esn_(config), head_(head) {}

void EsnPolicy::check_compatible(const env::Env& env, const env::ObservationFilter& filter) const {
  const int outputs = head_outputs(head_, env);  // checks the head against the env
  if (env.action_dim() > env::kMaxActionDim || filter.output_dim() > env::kMaxObservationDim) {
    throw std::invalid_argument("EsnPolicy: " + std::string(env.id()) +
                                " exceeds kMaxActionDim or kMaxObservationDim");
  }
  if (config().n_inputs != filter.output_dim()) {
    throw std::invalid_argument("EsnPolicy: the ESN has " + std::to_string(config().n_inputs) +
                                " inputs but the observation filter gives " +
                                std::to_string(filter.output_dim()));
  }
  if (config().n_outputs != outputs) {
    throw std::invalid_argument("EsnPolicy: the ESN has " + std::to_string(config().n_outputs) +
                                " outputs but the " + std::string(to_string(head_)) + " head on " +
                                std::string(env.id()) + " needs " + std::to_string(outputs));
  }
}

namespace {

bool all_finite(std::span<const double> y) noexcept {
  bool ok = true;
  for (const double v : y) ok &= std::isfinite(v);
  return ok;
}

// The step loop, instantiated per head so the head dispatch is resolved outside the loop.
template <HeadKind kHead>
EpisodeResult episode_loop(env::Env& env, const env::ObservationFilter& filter, Esn& esn,
                           std::uint64_t env_seed, rng::Stream& action_stream) {
  std::array<double, env::kMaxObservationDim> s_buf{};
  std::array<double, env::kMaxActionDim> a_buf{};
  const std::span<const double> s(s_buf.data(), static_cast<std::size_t>(filter.output_dim()));
  const std::span<double> action(a_buf.data(), static_cast<std::size_t>(env.action_dim()));
  const std::span<const double> low = env.action_low(), high = env.action_high();

  EpisodeResult result;
  std::span<const double> obs = env.reset(env_seed);
  for (;;) {
    filter.apply(obs, s_buf);
    const std::span<const double> y = esn.step(s);
    if (!all_finite(y)) {
      result.total_reward = std::numeric_limits<double>::quiet_NaN();
      return result;
    }
    env::StepResult r;
    if constexpr (kHead == HeadKind::kGreedy) {
      r = env.step(greedy_action(y));
    } else if constexpr (kHead == HeadKind::kSoftmax) {
      r = env.step(softmax_action(y, action_stream));
    } else if constexpr (kHead == HeadKind::kGaussian) {
      gaussian_action(y, low, high, action_stream, action);
      r = env.step(std::span<const double>(action));
    } else {
      deterministic_action(y, low, high, action);
      r = env.step(std::span<const double>(action));
    }
    result.total_reward += r.reward;
    ++result.steps;
    if (r.done()) {
      result.terminated = r.terminated;
      result.truncated = r.truncated;
      return result;
    }
    obs = env.observation();
  }
}

}  // namespace

EpisodeResult run_episode(env::Env& env, const env::ObservationFilter& filter, EsnPolicy& policy,
                          std::span<const double> theta, std::uint64_t env_seed,
                          rng::Stream& action_stream) {
  policy.check_compatible(env, filter);
  policy.set_theta(theta);
  policy.reset();
  switch (policy.head()) {
    case HeadKind::kGreedy:
      return episode_loop<HeadKind::kGreedy>(env, filter, policy.esn(), env_seed, action_stream);
    case HeadKind::kSoftmax:
      return episode_loop<HeadKind::kSoftmax>(env, filter, policy.esn(), env_seed, action_stream);
    case HeadKind::kGaussian:
      return episode_loop<HeadKind::kGaussian>(env, filter, policy.esn(), env_seed, action_stream);
    case HeadKind::kDeterministic:
      return episode_loop<HeadKind::kDeterministic>(env, filter, policy.esn(), env_seed, action_stream);
  }
  throw std::invalid_argument("run_episode: unknown head kind");
}

}  // namespace spsarl::policy
