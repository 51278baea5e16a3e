// Work-item execution: keyed seeds, θ± and the rollout.
#include "spsarl/train/episode_runner.hpp"

#include <stdexcept>

#include "spsarl/env/registry.hpp"
#include "spsarl/policy/head.hpp"
#include "spsarl/train/memory_estimate.hpp"
#include "spsarl/train/evaluator.hpp"

namespace spsarl::train {

policy::EsnConfig esn_config(const config::Config& c, const env::Env& env) {
  const env::ObservationFilter filter(env, env::parse_observation_mode(c.env.observation));
  const policy::HeadKind head = policy::parse_head_kind(c.policy.head);
  return policy::EsnConfig{
      .n_inputs = filter.output_dim(),
      .n_outputs = policy::head_outputs(head, env),
      .reservoir_size = c.policy.reservoir_size,
      .input_connectivity = c.policy.input_connectivity,
      .reservoir_connectivity = c.policy.reservoir_connectivity,
      .spectral_radius = c.policy.spectral_radius,
      .leaking_rate = c.policy.leaking_rate,
      .output_scaling = c.policy.output_scaling,
      // θ± keep W_h's sparsity pattern only with keep_sparsity or when W_h is never perturbed;
      // otherwise the sparse kernel could not serve a single perturbed episode.
      .kernel = c.spsa.keep_sparsity || c.spsa.variant == "output" ? policy::EsnKernel::kAuto
                                                                   : policy::EsnKernel::kDense,
  };
}

optim::SpsaOptions spsa_options(const config::Config& c) {
  optim::SpsaOptions o;
  o.gains = optim::SpsaGains{.l = c.spsa.learning_rate(), .c = c.spsa.c, .L = c.spsa.L,
                             .alpha = c.spsa.alpha, .gamma = c.spsa.gamma};
  o.variant = optim::parse_variant(c.spsa.variant);
  o.directions = c.spsa.directions;
  o.keep_sparsity = c.spsa.keep_sparsity;
  o.schedule = optim::parse_schedule(c.spsa.schedule);
  o.seed = c.run.seed;
  return o;
}

rng::Key episode_key(std::uint64_t run_seed, const WorkItem& item, bool crn,
                     rng::Purpose purpose) noexcept {
  const bool shared = crn && item.sign != Sign::kEvaluation;
  return rng::Key{.run_seed = run_seed,
                  .purpose = purpose,
                  .iteration = static_cast<std::uint64_t>(item.iteration),
                  .direction = static_cast<std::uint64_t>(item.direction),
                  .sign = shared ? 0u : static_cast<std::uint64_t>(item.sign),
                  .episode = static_cast<std::uint64_t>(item.episode)};
}

EpisodeRunner::EpisodeRunner(const config::Config& c)
    : seed_((check_memory_fits(c, available_memory_bytes()), c.run.seed)),  // refuse before θ_0 is built
      crn_(c.spsa.common_random_numbers),
      env_(env::make(c.env.id, env::Options{.max_episode_steps = c.env.max_episode_steps})),
      filter_(std::make_unique<env::ObservationFilter>(*env_, env::parse_observation_mode(c.env.observation))),
      esn_(esn_config(c, *env_)),
      layout_(policy::esn_layout(esn_)),
      theta0_(policy::initial_theta(esn_, c.run.seed)),
      spsa_(std::make_unique<optim::Spsa>(spsa_options(c), layout_, theta0_)),
      policy_(std::make_unique<policy::EsnPolicy>(esn_, policy::parse_head_kind(c.policy.head))),
      scratch_(theta0_.size()) {}

EpisodeOutcome EpisodeRunner::run(const optim::Ask& ask, const WorkItem& item,
                                  const Eigen::VectorXd& theta) {
  const Eigen::VectorXd* params = &theta;
  if (item.sign != Sign::kEvaluation) {
    if (item.iteration != ask.k) throw std::logic_error("EpisodeRunner: work item is not of the asked iteration");
    spsa_->perturbed(ask, item.direction, item.sign == Sign::kPlus ? +1 : -1, theta, scratch_);
    params = &scratch_;
  }
  const std::uint64_t env_seed = rng::derive_seed(episode_key(seed_, item, crn_, rng::Purpose::kEnvReset));
  rng::Stream actions(episode_key(seed_, item, crn_, rng::Purpose::kAction));
  const policy::EpisodeResult r = policy::run_episode(
      *env_, *filter_, *policy_, std::span<const double>(params->data(), static_cast<std::size_t>(params->size())),
      env_seed, actions);
  return EpisodeOutcome{.total_reward = r.total_reward, .steps = r.steps};
}

void SerialEvaluator::evaluate(const optim::Ask& ask, std::span<const WorkItem> items,
                               const Eigen::VectorXd& theta, std::span<EpisodeOutcome> out) {
  for (std::size_t i = 0; i < items.size(); ++i) out[i] = runner_.run(ask, items[i], theta);
}

}  // namespace spsarl::train
