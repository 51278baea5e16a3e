// One-step actor-critic on a shared ESN reservoir: the episode loop around LinearActorCritic.
#include "spsarl/baselines/actor_critic_algorithm.hpp"

#include "spsarl/baselines/policy_theta.hpp"

#include "spsarl/baselines/episodic_loop.hpp"

#include <fmt/format.h>

#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "spsarl/policy/head.hpp"

namespace spsarl::baselines {
namespace {

ActorCriticOptions options_of(const config::Config& c, const EsnTask& task) {
  if (c.run.method != config::Method::kActorCritic)
    throw std::invalid_argument("ActorCriticAlgorithm: run.method must be 'actor_critic', got '" +
                                std::string(config::to_string(c.run.method)) + "'");
  const policy::HeadKind head = c.policy.head;
  if (head == policy::HeadKind::kGreedy)
    throw std::invalid_argument("ActorCriticAlgorithm: needs a softmax or gaussian head");
  const bool gaussian = head == policy::HeadKind::kGaussian;
  const config::BaselineSection& b = c.baseline;
  return ActorCriticOptions{
      .kind = gaussian ? ActorKind::kGaussian : ActorKind::kSoftmax,
      .n_actions = gaussian ? task.esn_config().n_outputs / 2 : task.esn_config().n_outputs,
      .n_features = task.n_features(),
      .discount = b.discount,
      .entropy_bonus = b.entropy_bonus,
      .bootstrap_terminal = b.bootstrap_terminal,
      .actor = {.learning_rate = b.actor_learning_rate, .decay = b.rmsprop_decay, .epsilon = b.rmsprop_epsilon},
      .critic = {.learning_rate = b.critic_learning_rate, .beta1 = b.adam_beta1, .beta2 = b.adam_beta2,
                 .epsilon = b.adam_epsilon},
  };
}

optim::BlockLayout ac_layout(const policy::EsnConfig& esn, bool gaussian) {
  optim::BlockLayout l = policy::esn_layout(esn);
  const Eigen::Index n_h = esn.reservoir_size;
  Eigen::Index offset = l[2].offset;
  l.resize(2);
  auto add = [&](const char* name, Eigen::Index rows) {
    l.push_back({.name = name, .offset = offset, .rows = rows, .cols = n_h});
    offset += rows * n_h;
  };
  if (gaussian) {
    add("W_mu", esn.n_outputs / 2);
    add("W_sd", esn.n_outputs / 2);
  } else {
    add("W_logits", esn.n_outputs);
  }
  add("W_v", 1);
  return l;
}

const Eigen::VectorXd& find(const train::StateVectors& s, const char* name, Eigen::Index size) {
  const auto it = s.find(name);
  if (it == s.end()) throw std::invalid_argument(fmt::format("actor-critic state has no '{}'", name));
  if (it->second.size() != size)
    throw std::invalid_argument(fmt::format("actor-critic state '{}' has {} entries, expected {}", name,
                                            it->second.size(), size));
  return it->second;
}

}  // namespace

ActorCriticAlgorithm::ActorCriticAlgorithm(const config::Config& c)
    : config_(c),
      task_(c),
      gaussian_(c.policy.head == policy::HeadKind::kGaussian),
      layout_(ac_layout(task_.esn_config(), gaussian_)),
      ac_(options_of(c, task_)),
      h_next_(Eigen::VectorXd::Zero(task_.n_features())) {
  const Eigen::VectorXd& esn0 = task_.esn_theta_initial();
  eval_theta_ = esn0;
  const Eigen::Index n_res = task_.reservoir_size_in_theta();
  if (!gaussian_) {
    const optim::Block w_a = policy::esn_layout(task_.esn_config())[2];
    ac_.actor() = Eigen::Map<const Eigen::MatrixXd>(esn0.data() + w_a.offset, w_a.rows, w_a.cols);
  }  // Gaussian: the actor stays zero (the constructor's value)
  theta0_ = Eigen::VectorXd::Zero(optim::layout_size(layout_));
  theta0_.head(n_res) = esn0.head(n_res);
  theta_ = theta0_;
  sync_theta();
  theta0_ = theta_;
}

void ActorCriticAlgorithm::sync_theta() {
  const Eigen::MatrixXd& w = ac_.actor();
  const Eigen::Index n = w.rows();
  if (gaussian_) {
    copy_block(layout_, 2, w.topRows(n / 2), theta_);
    copy_block(layout_, 3, w.bottomRows(n / 2), theta_);
  } else {
    copy_block(layout_, 2, w, theta_);
  }
  copy_block(layout_, layout_.size() - 1, ac_.critic().transpose(), theta_);
  // The head's W_a is W_π itself ([W_mu; W_sd] for the Gaussian): the mapping `spsarl evaluate`
  // applies to a logged θ, so the two can never disagree.
  esn_policy_theta(layout_, theta_, policy::esn_layout(task_.esn_config()), eval_theta_);
}

void ActorCriticAlgorithm::load_theta() {
  const Eigen::Index n = ac_.actor().rows();
  auto block = [&](std::size_t i) {
    const optim::Block& b = layout_[i];
    return Eigen::Map<const Eigen::MatrixXd>(theta_.data() + b.offset, b.rows, b.cols);
  };
  if (gaussian_) {
    ac_.actor().topRows(n / 2) = block(2);
    ac_.actor().bottomRows(n / 2) = block(3);
  } else {
    ac_.actor() = block(2);
  }
  ac_.critic() = block(layout_.size() - 1).transpose();
}

train::StateVectors ActorCriticAlgorithm::state() const {
  const optim::Adam& adam = ac_.critic_optimizer();
  return {{"theta", theta_},
          {"actor_rmsprop_v", ac_.actor_optimizer().square_average()},
          {"critic_adam_m", adam.first_moment()},
          {"critic_adam_v", adam.second_moment()},
          {"critic_adam_t", Eigen::VectorXd::Constant(1, static_cast<double>(adam.step_count()))}};
}

void ActorCriticAlgorithm::restore(std::int64_t next_iteration, const train::StateVectors& state) {
  if (next_iteration < 0 || next_iteration > config_.run.iterations)
    throw std::invalid_argument(fmt::format("restore: iteration {} outside [0, {}]", next_iteration,
                                            config_.run.iterations));
  const Eigen::VectorXd& theta = find(state, "theta", theta_.size());
  const Eigen::Index n_res = task_.reservoir_size_in_theta();
  if (theta.head(n_res) != theta0_.head(n_res))
    throw std::invalid_argument("restore: the reservoir (W_s, W_h) differs from this config's θ_0");
  const Eigen::VectorXd& rms = find(state, "actor_rmsprop_v", ac_.actor().size());
  const Eigen::VectorXd& m = find(state, "critic_adam_m", ac_.critic().size());
  const Eigen::VectorXd& v = find(state, "critic_adam_v", ac_.critic().size());
  const double t = find(state, "critic_adam_t", 1)[0];
  if (!(t >= 0.0) || t != std::floor(t)) throw std::invalid_argument("actor-critic state: bad critic_adam_t");
  ac_.actor_optimizer().restore(rms);
  ac_.critic_optimizer().restore(m, v, static_cast<std::int64_t>(t));
  theta_ = theta;
  load_theta();
  sync_theta();
  next_k_ = next_iteration;
}

TrainingEpisode ActorCriticAlgorithm::train_episode(std::int64_t k) {
  const std::uint64_t seed = config_.run.seed;
  rng::Stream actions(training_key(seed, k, rng::Purpose::kAction));
  env::Env& env = task_.environment();
  std::array<double, env::kMaxActionDim> a_buf{};
  const std::span<double> action(a_buf.data(), static_cast<std::size_t>(env.action_dim()));

  TrainingEpisode ep;
  double sq = 0.0;
  Eigen::Map<const Eigen::VectorXd> h = task_.begin_episode(rng::derive_seed(training_key(seed, k, rng::Purpose::kEnvReset)));
  for (;;) {
    env::StepResult r;
    if (gaussian_) {
      ac_.act(h, env.action_low(), env.action_high(), actions, action);
      r = env.step(std::span<const double>(action));
    } else {
      r = env.step(ac_.act(h, actions));
    }
    ep.total_reward += r.reward;
    ++ep.steps;
    // h' of the observation after the step: used unless the step terminated (and then only with
    // bootstrap_terminal). A truncated step bootstraps on it: the time limit is not terminal.
    if (!r.terminated || config_.baseline.bootstrap_terminal) h_next_ = task_.advance();
    const double delta = ac_.update(r.reward, r.terminated, h_next_);
    sq += delta * delta;
    if (r.done()) break;
  }
  ep.td_error_norm = std::sqrt(sq);
  return ep;
}

train::TrainResult ActorCriticAlgorithm::run(train::TrainerObserver& observer) {
  return run_episodic(next_k_, config_.run.iterations, theta_, observer,
                      EpisodicSteps{.learning_rate = config_.baseline.actor_learning_rate,
                                    .train = [this](std::int64_t k) { return train_episode(k); },
                                    .finite = [this] { return ac_.actor().allFinite() && ac_.critic().allFinite(); },
                                    .evaluate =
                                        [this](std::int64_t k) {
                                          sync_theta();
                                          return task_.evaluate(k, eval_theta_);
                                        },
                                    .diverged = "the actor or critic"});
}

}  // namespace spsarl::baselines
