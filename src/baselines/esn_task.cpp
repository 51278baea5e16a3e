// The environment, reservoir and evaluation protocol the baselines share with SPSA.
#include "spsarl/baselines/esn_task.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "spsarl/env/registry.hpp"
#include "spsarl/policy/head.hpp"
#include "spsarl/train/episode_runner.hpp"
#include "spsarl/train/work_item.hpp"

namespace spsarl::baselines {

EsnTask::EsnTask(train::TaskSetup task, const EsnTaskOptions& o)
    : seed_(o.run_seed),
      crn_(o.common_random_numbers),
      bias_(o.readout_bias),
      evaluation_episodes_(o.evaluation_episodes),
      task_(std::move(task)),
      reservoir_params_(task_.layout[0].size() + task_.layout[1].size()),
      check_(*task_.env),
      policy_(task_.policy, task_.head),
      x_(Eigen::VectorXd::Ones(n_features())),
      eval_readout_(Eigen::MatrixXd::Zero(task_.policy.esn.n_outputs, n_features()), bias_) {
  const policy::HeadKind head = task_.head;
  if (head != policy::HeadKind::kGreedy && head != policy::HeadKind::kSoftmax &&
      head != policy::HeadKind::kGaussian)
    throw std::invalid_argument("baselines: the head must be greedy, softmax or gaussian");
  policy_.check_compatible(*task_.env, *task_.filter);
  const Eigen::VectorXd& theta0 = task_.theta_initial;
  policy_.set_theta({theta0.data(), static_cast<std::size_t>(theta0.size())});
}

Eigen::Map<const Eigen::VectorXd> EsnTask::begin_episode(std::uint64_t env_seed) {
  policy_.reset();
  episode_seed_ = env_seed;
  episode_steps_ = 0;
  try {
    task_.env->reset(env_seed);
  } catch (...) {
    env::rethrow_as_env_error(*task_.env, 0, env_seed);
  }
  check_(task_.env->observation(), 0, env_seed);
  return advance();
}

namespace {

template <class Action>
env::StepResult checked_step(env::Env& e, const env::ObservationCheck& check, Action action, std::uint64_t seed,
                             int& steps) {
  env::StepResult r;
  try {
    r = e.step(action);
  } catch (...) {
    env::rethrow_as_env_error(e, steps + 1, seed);
  }
  ++steps;
  check(e.observation(), steps, seed);
  if (!std::isfinite(r.reward)) [[unlikely]]
    throw env::EnvError(e.id(), steps, seed, "the reward is " + std::to_string(r.reward));
  return r;
}

}  // namespace

env::StepResult EsnTask::step(int action) {
  return checked_step(*task_.env, check_, action, episode_seed_, episode_steps_);
}

env::StepResult EsnTask::step(std::span<const double> action) {
  return checked_step(*task_.env, check_, action, episode_seed_, episode_steps_);
}

Eigen::Map<const Eigen::VectorXd> EsnTask::advance() {
  const std::span<double> s = policy_.input_buffer();
  task_.filter->apply(task_.env->observation(), s);
  policy::Esn& esn = policy_.esn();
  esn.step(s);
  const std::span<const double> h = esn.state();
  // x = [h; 1]: the 1 stays in x_'s last entry (set once); a bias is the last column of W.
  x_.head(static_cast<Eigen::Index>(h.size())) =
      Eigen::Map<const Eigen::VectorXd>(h.data(), static_cast<Eigen::Index>(h.size()));
  return {x_.data(), x_.size()};
}

EsnTask::Evaluation EsnTask::evaluate(std::int64_t k, const Eigen::MatrixXd& readout) {
  if (readout.rows() != task_.policy.esn.n_outputs || readout.cols() != x_.size())
    throw std::logic_error("EsnTask::evaluate: readout shape does not match the head and features");
  eval_readout_.set_weights(readout);
  Evaluation out;
  for (int e = 0; e < evaluation_episodes_; ++e) {
    const train::WorkItem item{.iteration = k, .direction = 0, .sign = train::Sign::kEvaluation, .episode = e};
    const std::uint64_t env_seed = rng::derive_seed(train::episode_key(seed_, item, crn_, rng::Purpose::kEnvReset));
    rng::Stream actions(train::episode_key(seed_, item, crn_, rng::Purpose::kAction));
    // The rollout `spsarl evaluate` runs on a baseline's θ: one code path for the actions.
    const policy::EpisodeResult r = policy::run_loaded_episode(
        *task_.env, *task_.filter, policy_, env_seed, actions, {.readout = &eval_readout_});
    out.mean_return += r.total_reward;
    out.steps += r.steps;
  }
  out.mean_return /= evaluation_episodes_;
  return out;
}

void copy_block(const optim::BlockLayout& layout, std::size_t block, const Eigen::Ref<const Eigen::MatrixXd>& m,
                Eigen::VectorXd& theta) {
  const optim::Block& b = layout.at(block);
  if (m.rows() != b.rows || m.cols() != b.cols) throw std::logic_error("copy_block: shape mismatch for " + b.name);
  Eigen::Map<Eigen::MatrixXd>(theta.data() + b.offset, b.rows, b.cols) = m;
}

}  // namespace spsarl::baselines
