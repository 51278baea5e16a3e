// The environment, reservoir and evaluation protocol the baselines share with SPSA.
#include "spsarl/baselines/esn_task.hpp"

#include <stdexcept>

#include "spsarl/env/registry.hpp"
#include "spsarl/policy/head.hpp"
#include "spsarl/train/episode_runner.hpp"
#include "spsarl/train/work_item.hpp"

namespace spsarl::baselines {

EsnTask::EsnTask(const config::Config& c)
    : seed_(c.run.seed),
      crn_(c.spsa.common_random_numbers),
      evaluation_episodes_(c.spsa.evaluation_episodes),
      task_(train::make_esn_setup(c)),
      reservoir_params_(task_.layout[0].size() + task_.layout[1].size()),
      esn_(task_.esn),
      eval_policy_(std::make_unique<policy::EsnPolicy>(task_.esn, task_.head)),
      s_(Eigen::VectorXd::Zero(task_.filter->output_dim())) {
  eval_policy_->check_compatible(*task_.env, *task_.filter);
  // The training ESN only provides h_t: its readout (θ_0's W_a) is computed but never used.
  const Eigen::VectorXd& theta0 = task_.theta_initial;
  esn_.set_theta({theta0.data(), static_cast<std::size_t>(theta0.size())});
}

Eigen::Map<const Eigen::VectorXd> EsnTask::begin_episode(std::uint64_t env_seed) {
  esn_.reset();
  task_.env->reset(env_seed);
  return advance();
}

Eigen::Map<const Eigen::VectorXd> EsnTask::advance() {
  const std::span<double> s(s_.data(), static_cast<std::size_t>(s_.size()));
  task_.filter->apply(task_.env->observation(), s);
  esn_.step(s);
  const std::span<const double> h = esn_.state();
  return {h.data(), static_cast<Eigen::Index>(h.size())};
}

EsnTask::Evaluation EsnTask::evaluate(std::int64_t k, const Eigen::VectorXd& esn_theta) {
  Evaluation out;
  for (int e = 0; e < evaluation_episodes_; ++e) {
    const train::WorkItem item{.iteration = k, .direction = 0, .sign = train::Sign::kEvaluation, .episode = e};
    const std::uint64_t env_seed = rng::derive_seed(train::episode_key(seed_, item, crn_, rng::Purpose::kEnvReset));
    rng::Stream actions(train::episode_key(seed_, item, crn_, rng::Purpose::kAction));
    const policy::EpisodeResult r = policy::run_episode(
        *task_.env, *task_.filter, *eval_policy_, {esn_theta.data(), static_cast<std::size_t>(esn_theta.size())}, env_seed,
        actions);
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
