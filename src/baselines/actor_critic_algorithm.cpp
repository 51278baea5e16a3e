// One-step actor-critic on a shared ESN reservoir: the episode loop around LinearActorCritic.
#include "spsarl/baselines/actor_critic_algorithm.hpp"

#include "spsarl/baselines/episodic_loop.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "spsarl/policy/head.hpp"

namespace spsarl::baselines {
namespace {

ActorCriticOptions options_of(const config::BaselineSection& b, const EsnTask& task) {
  const policy::HeadKind head = task.head();
  if (head == policy::HeadKind::kGreedy)
    throw std::invalid_argument("ActorCriticAlgorithm: needs a softmax or gaussian head");
  const bool gaussian = head == policy::HeadKind::kGaussian;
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

// [W_s, W_h], then per readout its weights and (with a bias) its bias column: softmax W_logits
// (b_logits); Gaussian W_mu (b_mu), W_sd (b_sd); the critic W_v (b_v).
optim::BlockLayout ac_layout(const policy::EsnConfig& esn, bool gaussian, bool bias) {
  optim::BlockLayout l = policy::esn_layout(esn);
  const Eigen::Index n_h = esn.reservoir_size;
  Eigen::Index offset = l[2].offset;
  l.resize(2);
  auto add = [&](const char* name, Eigen::Index rows) {
    l.push_back({.name = std::string("W_") + name, .offset = offset, .rows = rows, .cols = n_h});
    offset += rows * n_h;
    if (!bias) return;
    l.push_back({.name = std::string("b_") + name, .offset = offset, .rows = rows, .cols = 1});
    offset += rows;
  };
  if (gaussian) {
    add("mu", esn.n_outputs / 2);
    add("sd", esn.n_outputs / 2);
  } else {
    add("logits", esn.n_outputs);
  }
  add("v", 1);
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

ActorCriticAlgorithm::ActorCriticAlgorithm(BaselineSpec spec)
    : baseline_(spec.baseline),
      iterations_(spec.iterations),
      task_(std::move(spec.task), spec.task_options),
      gaussian_(task_.head() == policy::HeadKind::kGaussian),
      layout_(ac_layout(task_.esn_config(), gaussian_, task_.bias())),
      ac_(options_of(baseline_, task_)),
      h_next_(Eigen::VectorXd::Zero(task_.n_features())),
      action_(Eigen::VectorXd::Zero(gaussian_ ? task_.environment().action_dim() : 0)) {
  const Eigen::VectorXd& esn0 = task_.esn_theta_initial();
  const Eigen::Index n_res = task_.reservoir_size_in_theta();
  if (!gaussian_) {
    const optim::Block w_a = policy::esn_layout(task_.esn_config())[2];
    ac_.actor().leftCols(w_a.cols) =
        Eigen::Map<const Eigen::MatrixXd>(esn0.data() + w_a.offset, w_a.rows, w_a.cols);
  }  // Gaussian: the actor stays zero (the constructor's value); every bias starts at zero
  theta0_ = Eigen::VectorXd::Zero(optim::layout_size(layout_));
  theta0_.head(n_res) = esn0.head(n_res);
  theta_ = theta0_;
  sync_theta();
  theta0_ = theta_;
}

// Each readout's rows, split into θ's blocks in layout order: [W | b] → W_<name>, b_<name>.
template <class Visit>
void ActorCriticAlgorithm::for_each_part(Visit&& visit) {
  const Eigen::Index n_h = task_.reservoir_units();
  const Eigen::Index n = ac_.actor().rows();
  std::size_t block = 2;
  auto readout = [&](auto&& rows) {
    visit(layout_[block++], rows.leftCols(n_h));
    if (task_.bias()) visit(layout_[block++], rows.rightCols(1));
  };
  if (gaussian_) {
    readout(ac_.actor().topRows(n / 2));
    readout(ac_.actor().bottomRows(n / 2));
  } else {
    readout(ac_.actor().topRows(n));
  }
  readout(ac_.critic().transpose());
}

void ActorCriticAlgorithm::sync_theta() {
  for_each_part([&](const optim::Block& b, auto&& part) {
    Eigen::Map<Eigen::MatrixXd>(theta_.data() + b.offset, b.rows, b.cols) = part;
  });
}

void ActorCriticAlgorithm::load_theta() {
  for_each_part([&](const optim::Block& b, auto&& part) {
    part = Eigen::Map<const Eigen::MatrixXd>(theta_.data() + b.offset, b.rows, b.cols);
  });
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
  if (next_iteration < 0 || next_iteration > iterations_)
    throw std::invalid_argument(fmt::format("restore: iteration {} outside [0, {}]", next_iteration,
                                            iterations_));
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
  const std::uint64_t seed = task_.run_seed();
  rng::Stream actions(training_key(seed, k, rng::Purpose::kAction));
  env::Env& env = task_.environment();
  const std::span<double> action(action_.data(), static_cast<std::size_t>(action_.size()));

  TrainingEpisode ep;
  double sq = 0.0;
  Eigen::Map<const Eigen::VectorXd> h = task_.begin_episode(rng::derive_seed(training_key(seed, k, rng::Purpose::kEnvReset)));
  for (;;) {
    env::StepResult r;
    if (gaussian_) {
      ac_.act(h, env.action_low(), env.action_high(), actions, action);
      r = task_.step(std::span<const double>(action));
    } else {
      r = task_.step(ac_.act(h, actions));
    }
    ep.total_reward += r.reward;
    ++ep.steps;
    // h' of the observation after the step: used unless the step terminated (and then only with
    // bootstrap_terminal). A truncated step bootstraps on it: the time limit is not terminal.
    if (!r.terminated || baseline_.bootstrap_terminal) h_next_ = task_.advance();
    const double delta = ac_.update(r.reward, r.terminated, h_next_);
    sq += delta * delta;
    if (r.done()) break;
  }
  ep.td_error_norm = std::sqrt(sq);
  return ep;
}

train::TrainResult ActorCriticAlgorithm::run(train::TrainerObserver& observer) {
  return run_episodic(
      next_k_, iterations_, theta_, observer,
      EpisodicSteps{.learning_rate = baseline_.actor_learning_rate,
                    .train = [this](std::int64_t k) { return train_episode(k); },
                    .check =
                        [this] {
                          const double max = baseline_.max_readout_norm;
                          std::string p = readout_problem("the actor readout", ac_.actor(), max);
                          return p.empty()
                                     ? readout_problem("the critic readout", ac_.critic(), max)
                                     : p;
                        },
                    .evaluate =
                        [this](std::int64_t k) {
                          sync_theta();
                          return task_.evaluate(k, ac_.actor());
                        }});
}

}  // namespace spsarl::baselines
