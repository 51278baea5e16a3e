// The environment, reservoir and evaluation protocol the baselines share with SPSA.
#include "spsarl/baselines/esn_task.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "spsarl/env/registry.hpp"
#include "spsarl/policy/head.hpp"
#include "spsarl/train/episode_runner.hpp"
#include "spsarl/train/work_item.hpp"

namespace spsarl::baselines {

EsnTask::EsnTask(const config::Config& c)
    : seed_(c.run.seed),
      crn_(c.spsa.common_random_numbers),
      bias_(c.baseline.readout_bias),
      evaluation_episodes_(c.spsa.evaluation_episodes),
      task_(train::make_esn_setup(c)),
      reservoir_params_(task_.layout[0].size() + task_.layout[1].size()),
      esn_(task_.esn),
      x_(Eigen::VectorXd::Ones(n_features())),
      y_(Eigen::VectorXd::Zero(task_.esn.n_outputs)),
      s_(Eigen::VectorXd::Zero(task_.filter->output_dim())),
      a_(Eigen::VectorXd::Zero(task_.env->action_dim())) {
  const policy::HeadKind head = task_.head;
  if (head != policy::HeadKind::kGreedy && head != policy::HeadKind::kSoftmax &&
      head != policy::HeadKind::kGaussian)
    throw std::invalid_argument("baselines: the head must be greedy, softmax or gaussian");
  policy::EsnPolicy(task_.esn, head).check_compatible(*task_.env, *task_.filter);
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
  // x = [h; 1]: the 1 stays in x_'s last entry (set once); a bias is the last column of W.
  x_.head(static_cast<Eigen::Index>(h.size())) =
      Eigen::Map<const Eigen::VectorXd>(h.data(), static_cast<Eigen::Index>(h.size()));
  return {x_.data(), x_.size()};
}

double EsnTask::episode(std::uint64_t env_seed, rng::Stream& actions,
                        const Eigen::MatrixXd& readout, std::int64_t& steps) {
  env::Env& env = *task_.env;
  const std::span<double> action(a_.data(), static_cast<std::size_t>(a_.size()));
  const std::span<const double> y(y_.data(), static_cast<std::size_t>(y_.size()));
  double total = 0.0;
  (void)begin_episode(env_seed);  // x_ holds the features of the current observation
  for (;;) {
    y_.noalias() = readout * x_;
    if (!y_.allFinite()) return std::numeric_limits<double>::quiet_NaN();
    env::StepResult r;
    switch (task_.head) {
      case policy::HeadKind::kGreedy:
        r = env.step(policy::greedy_action(y));
        break;
      case policy::HeadKind::kSoftmax:
        r = env.step(policy::softmax_action(y, actions));
        break;
      default:  // kGaussian (the constructor admits no other head)
        policy::gaussian_action(y, env.action_low(), env.action_high(), actions, action);
        r = env.step(std::span<const double>(action));
    }
    total += r.reward;
    ++steps;
    if (r.done()) return total;
    (void)advance();
  }
}

EsnTask::Evaluation EsnTask::evaluate(std::int64_t k, const Eigen::MatrixXd& readout) {
  if (readout.rows() != y_.size() || readout.cols() != x_.size())
    throw std::logic_error("EsnTask::evaluate: readout shape does not match the head and features");
  Evaluation out;
  for (int e = 0; e < evaluation_episodes_; ++e) {
    const train::WorkItem item{.iteration = k, .direction = 0, .sign = train::Sign::kEvaluation, .episode = e};
    const std::uint64_t env_seed = rng::derive_seed(train::episode_key(seed_, item, crn_, rng::Purpose::kEnvReset));
    rng::Stream actions(train::episode_key(seed_, item, crn_, rng::Purpose::kAction));
    out.mean_return += episode(env_seed, actions, readout, out.steps);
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
