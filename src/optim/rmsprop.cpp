// RMSProp: see rmsprop.hpp.
#include "spsarl/optim/rmsprop.hpp"

#include <cmath>
#include <stdexcept>

namespace spsarl::optim {

RmsProp::RmsProp(const RmsPropOptions& options, Eigen::Index size)
    : options_(options), v_(Eigen::VectorXd::Zero(size)) {
  if (!(options.learning_rate > 0.0) || !std::isfinite(options.learning_rate))
    throw std::invalid_argument("RmsProp: learning rate must be positive and finite");
  if (!(options.decay >= 0.0 && options.decay < 1.0)) throw std::invalid_argument("RmsProp: decay must be in [0, 1)");
  if (!(options.epsilon > 0.0)) throw std::invalid_argument("RmsProp: epsilon must be positive");
}

void RmsProp::step(Eigen::Ref<Eigen::VectorXd> theta, const Eigen::Ref<const Eigen::VectorXd>& g) noexcept {
  const double a = options_.decay;
  v_.array() = a * v_.array() + (1.0 - a) * g.array().square();
  theta.array() -= options_.learning_rate * g.array() / (v_.array().sqrt() + options_.epsilon);
}

void RmsProp::restore(const Eigen::VectorXd& square_average) {
  if (square_average.size() != v_.size()) throw std::invalid_argument("RmsProp::restore: wrong size");
  v_ = square_average;
}

}  // namespace spsarl::optim
