// The episode rollout: filter → ESN → head → env, on the policy's buffers, with no allocation.
#include "spsarl/policy/rollout.hpp"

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

EsnPolicy::EsnPolicy(const EsnConfig& config, HeadKind head)
    : esn_(config),
      head_(head),
      input_(Eigen::VectorXd::Zero(config.n_inputs)),
      action_(Eigen::VectorXd::Zero(head == HeadKind::kGaussian ? config.n_outputs / 2 : 0)) {}

void EsnPolicy::check_compatible(const env::Env& env, const env::ObservationFilter& filter) const {
  const int outputs = head_outputs(head_, env);  // checks the head against the env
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
EpisodeResult episode_loop(env::Env& env, const env::ObservationFilter& filter, EsnPolicy& policy,
                           std::uint64_t env_seed, rng::Stream& action_stream) {
  // Sizes were checked by check_compatible: s_t has filter.output_dim() values, the Gaussian
  // action env.action_dim().
  Esn& esn = policy.esn();
  const std::span<double> s_buf = policy.input_buffer();
  const std::span<const double> s = s_buf;
  const std::span<double> action = policy.action_buffer();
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
    } else {
      gaussian_action(y, low, high, action_stream, action);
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
      return episode_loop<HeadKind::kGreedy>(env, filter, policy, env_seed, action_stream);
    case HeadKind::kSoftmax:
      return episode_loop<HeadKind::kSoftmax>(env, filter, policy, env_seed, action_stream);
    case HeadKind::kGaussian:
      return episode_loop<HeadKind::kGaussian>(env, filter, policy, env_seed, action_stream);
  }
  throw std::invalid_argument("run_episode: unknown head kind");
}

}  // namespace spsarl::policy
