// The double readout y = W [h; 1] of the baselines: see linear_readout.hpp.
#include "spsarl/policy/linear_readout.hpp"

#include <stdexcept>
#include <string>
#include <utility>

namespace spsarl::policy {

LinearReadout::LinearReadout(Eigen::MatrixXd w, bool bias)
    : w_(std::move(w)),
      bias_(bias),
      x_(Eigen::VectorXd::Ones(w_.cols())),
      y_(Eigen::VectorXd::Zero(w_.rows())) {
  if (w_.rows() < 1 || n_state() < 1)
    throw std::invalid_argument("LinearReadout: W has " + std::to_string(w_.rows()) + " rows and " +
                                std::to_string(w_.cols()) + " columns, too few for a readout" +
                                (bias_ ? " with a bias" : ""));
}

void LinearReadout::set_weights(const Eigen::Ref<const Eigen::MatrixXd>& w) {
  if (w.rows() != w_.rows() || w.cols() != w_.cols())
    throw std::invalid_argument("LinearReadout::set_weights: the shape differs from the readout's");
  w_ = w;
}

std::span<const double> LinearReadout::apply(std::span<const double> h) noexcept {
  x_.head(n_state()) = Eigen::Map<const Eigen::VectorXd>(h.data(), n_state());
  y_.noalias() = w_ * x_;
  return {y_.data(), static_cast<std::size_t>(y_.size())};
}

}  // namespace spsarl::policy
