// Semi-gradient TD(0) for a linear Q readout: see td.hpp.
#include "spsarl/baselines/td.hpp"

#include <algorithm>
#include <stdexcept>

#include "spsarl/policy/head.hpp"

namespace spsarl::baselines {

double epsilon_at(std::int64_t k, double start, double end, std::int64_t decay_iterations) noexcept {
  if (decay_iterations <= 0 || k >= decay_iterations) return end;
  const double f = static_cast<double>(k) / static_cast<double>(decay_iterations);
  return start + (end - start) * f;
}

int epsilon_greedy(std::span<const double> q, double epsilon, rng::Stream& stream) noexcept {
  if (stream.uniform() < epsilon) return static_cast<int>(stream.below(q.size()));
  return policy::greedy_action(q);
}

LinearTd::LinearTd(TdRule rule, int n_actions, int n_features, double discount,
                   double learning_rate, bool normalized_step)
    : rule_(rule),
      discount_(discount),
      lr_(learning_rate),
      normalized_(normalized_step),
      w_(Eigen::MatrixXd::Zero(n_actions, n_features)),
      h_(Eigen::VectorXd::Zero(n_features)),
      q_(Eigen::VectorXd::Zero(n_actions)),
      q_next_(Eigen::VectorXd::Zero(n_actions)) {
  if (n_actions < 1 || n_features < 1) throw std::invalid_argument("LinearTd: sizes must be positive");
}

int LinearTd::start(const Eigen::Ref<const Eigen::VectorXd>& h, double epsilon, rng::Stream& stream) noexcept {
  h_ = h;
  q_.noalias() = w_ * h_;
  a_ = epsilon_greedy({q_.data(), static_cast<std::size_t>(q_.size())}, epsilon, stream);
  return a_;
}

int LinearTd::observe(double reward, StepEnd end, const Eigen::Ref<const Eigen::VectorXd>& h_next,
                      double epsilon, rng::Stream& stream) noexcept {
  int a_next = -1;
  double next_value = 0.0;
  if (end != StepEnd::kTerminated) {
    q_next_.noalias() = w_ * h_next;
    a_next = epsilon_greedy({q_next_.data(), static_cast<std::size_t>(q_next_.size())}, epsilon, stream);
    next_value = rule_ == TdRule::kQLearning ? q_next_.maxCoeff() : q_next_[a_next];
  }
  delta_ = td_target(reward, next_value, discount_, end) - q_[a_];
  const double step = normalized_ ? lr_ / (1.0 + h_.squaredNorm()) : lr_;
  w_.row(a_) += (step * delta_) * h_.transpose();
  if (a_next >= 0) {
    h_ = h_next;
    a_ = a_next;
    q_.noalias() = w_ * h_;  // after the update: the Q(h, a) of the next TD error
  }
  return a_next;
}

}  // namespace spsarl::baselines
