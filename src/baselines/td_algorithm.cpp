// ESN Q-learning / SARSA: the episode loop around LinearTd (td.hpp).
#include "spsarl/baselines/td_algorithm.hpp"

#include "spsarl/baselines/episodic_loop.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace spsarl::baselines {
namespace {

optim::BlockLayout td_layout(const policy::EsnConfig& esn, bool bias) {
  optim::BlockLayout l = policy::esn_layout(esn);
  l[2].name = "W_q";
  if (bias)
    l.push_back({.name = "b_q", .offset = l[2].offset + l[2].size(), .rows = l[2].rows, .cols = 1});
  return l;
}

}  // namespace

TdAlgorithm::TdAlgorithm(TdRule rule, BaselineSpec spec)
    : baseline_(spec.baseline),
      iterations_(spec.iterations),
      task_(std::move(spec.task), spec.task_options),
      layout_(td_layout(task_.esn_config(), task_.bias())),
      td_(rule, task_.esn_config().n_outputs, task_.n_features(), baseline_.discount, baseline_.learning_rate,
          baseline_.normalized_step) {
  const optim::Block& q = layout_[2];
  // "output": W_q starts from θ_0's W_a, so [W_s, W_h, W_q] is the SPSA runs' θ_0 (same init);
  // "zero": W_q = 0. The bias starts at 0 either way.
  theta0_ = Eigen::VectorXd::Zero(optim::layout_size(layout_));
  const Eigen::VectorXd& esn0 = task_.esn_theta_initial();
  theta0_.head(esn0.size()) = esn0;
  if (baseline_.q_init == config::QInit::kZero) theta0_.segment(q.offset, q.size()).setZero();
  theta_ = theta0_;
  load_weights();
}

void TdAlgorithm::sync_theta() {
  const Eigen::Index n_h = task_.reservoir_units();
  copy_block(layout_, 2, td_.weights().leftCols(n_h), theta_);
  if (task_.bias()) copy_block(layout_, 3, td_.weights().rightCols(1), theta_);
}

void TdAlgorithm::load_weights() {
  // θ's W_q and b_q blocks are contiguous and column-major: together they are [W_q | b_q].
  const optim::Block& q = layout_[2];
  td_.weights() =
      Eigen::Map<const Eigen::MatrixXd>(theta_.data() + q.offset, q.rows, task_.n_features());
}

void TdAlgorithm::restore(std::int64_t next_iteration, const train::StateVectors& state) {
  const auto it = state.find("theta");
  if (it == state.end()) throw std::invalid_argument("TD state has no 'theta'");
  if (it->second.size() != theta_.size())
    throw std::invalid_argument(fmt::format("restore: θ has {} parameters, the config needs {}", it->second.size(),
                                            theta_.size()));
  if (next_iteration < 0 || next_iteration > iterations_)
    throw std::invalid_argument(fmt::format("restore: iteration {} outside [0, {}]", next_iteration,
                                            iterations_));
  // W_s and W_h are fixed: a state whose reservoir differs from θ_0's belongs to another run.
  const Eigen::Index n_res = task_.reservoir_size_in_theta();
  if (it->second.head(n_res) != theta0_.head(n_res))
    throw std::invalid_argument("restore: the reservoir (W_s, W_h) differs from this config's θ_0");
  theta_ = it->second;
  load_weights();
  next_k_ = next_iteration;
}

TrainingEpisode TdAlgorithm::train_episode(std::int64_t k) {
  const config::BaselineSection& b = baseline_;
  const double eps = epsilon_at(k, b.epsilon_start, b.epsilon_end, b.epsilon_decay_iterations);
  const std::uint64_t seed = task_.run_seed();
  rng::Stream explore(training_key(seed, k, rng::Purpose::kExplore));

  TrainingEpisode ep;
  double sq = 0.0;
  int a = td_.start(task_.begin_episode(rng::derive_seed(training_key(seed, k, rng::Purpose::kEnvReset))), eps,
                    explore);
  for (;;) {
    const env::StepResult r = task_.step(a);
    ep.total_reward += r.reward;
    ++ep.steps;
    if (r.terminated) {
      td_.observe(r.reward, StepEnd::kTerminated, Eigen::VectorXd::Zero(0), eps, explore);
    } else {
      // Truncation bootstraps on h' like a normal step: the time limit is not a state of the task.
      a = td_.observe(r.reward, r.truncated ? StepEnd::kTruncated : StepEnd::kNormal, task_.advance(), eps, explore);
    }
    sq += td_.last_td_error() * td_.last_td_error();
    if (r.done()) break;
  }
  ep.td_error_norm = std::sqrt(sq);
  return ep;
}

train::TrainResult TdAlgorithm::run(train::TrainerObserver& observer) {
  return run_episodic(next_k_, iterations_, theta_, observer,
                      EpisodicSteps{.learning_rate = baseline_.learning_rate,
                                    .train = [this](std::int64_t k) { return train_episode(k); },
                                    .check =
                                        [this] {
                                          return readout_problem("the Q readout", td_.weights(),
                                                                 baseline_.max_readout_norm);
                                        },
                                    .evaluate =
                                        [this](std::int64_t k) {
                                          sync_theta();
                                          return task_.evaluate(k, td_.weights());
                                        }});
}

}  // namespace spsarl::baselines
