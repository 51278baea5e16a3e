// A straightforward double-precision ESN (eqs. (3)-(4) with Eigen's dense products and
// std::tanh). Not used for training: it is the yardstick that tests and benchmarks hold the fast
// float kernel of esn.hpp against.
#pragma once

#include "spsarl/policy/esn.hpp"

#include <Eigen/Core>

#include <cmath>
#include <span>
#include <stdexcept>

namespace spsarl::policy {

/// The naive double ESN. Same interface shape as Esn (set_theta, reset, set_state, step).
class ReferenceEsn {
 public:
  explicit ReferenceEsn(const EsnConfig& config)
      : config_(config),
        layout_(esn_layout(config)),
        w_s_(Eigen::MatrixXd::Zero(config.reservoir_size, config.n_inputs)),
        w_h_(Eigen::MatrixXd::Zero(config.reservoir_size, config.reservoir_size)),
        w_a_(Eigen::MatrixXd::Zero(config.n_outputs, config.reservoir_size)),
        h_(Eigen::VectorXd::Zero(config.reservoir_size)),
        pre_(Eigen::VectorXd::Zero(config.reservoir_size)),
        y_(Eigen::VectorXd::Zero(config.n_outputs)) {}

  void set_theta(std::span<const double> theta) {
    if (static_cast<Eigen::Index>(theta.size()) != optim::layout_size(layout_))
      throw std::invalid_argument("ReferenceEsn::set_theta: wrong size");
    w_s_ = Eigen::Map<const Eigen::MatrixXd>(theta.data() + layout_[0].offset, layout_[0].rows, layout_[0].cols);
    w_h_ = Eigen::Map<const Eigen::MatrixXd>(theta.data() + layout_[1].offset, layout_[1].rows, layout_[1].cols);
    w_a_ = Eigen::Map<const Eigen::MatrixXd>(theta.data() + layout_[2].offset, layout_[2].rows, layout_[2].cols);
  }
  void reset() noexcept { h_.setZero(); }
  void set_state(std::span<const double> h) {
    h_ = Eigen::Map<const Eigen::VectorXd>(h.data(), static_cast<Eigen::Index>(h.size()));
  }

  /// Eq. (3) then eq. (4); returns y_t.
  std::span<const double> step(std::span<const double> input) {
    const Eigen::Map<const Eigen::VectorXd> s(input.data(), static_cast<Eigen::Index>(input.size()));
    pre_.noalias() = w_h_ * h_;
    pre_.noalias() += w_s_ * s;
    const double beta = config_.leaking_rate;
    for (Eigen::Index i = 0; i < h_.size(); ++i) h_[i] = (1.0 - beta) * h_[i] + beta * std::tanh(pre_[i]);
    y_.noalias() = w_a_ * h_;
    return {y_.data(), static_cast<std::size_t>(y_.size())};
  }

  [[nodiscard]] std::span<const double> state() const noexcept {
    return {h_.data(), static_cast<std::size_t>(h_.size())};
  }

 private:
  EsnConfig config_;
  optim::BlockLayout layout_;
  Eigen::MatrixXd w_s_, w_h_, w_a_;
  Eigen::VectorXd h_, pre_, y_;
};

}  // namespace spsarl::policy
