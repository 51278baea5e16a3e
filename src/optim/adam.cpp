// Adam: see adam.hpp.
#include "spsarl/optim/adam.hpp"

#include <cmath>
#include <stdexcept>

namespace spsarl::optim {

Adam::Adam(const AdamOptions& options, Eigen::Index size)
    : options_(options), m_(Eigen::VectorXd::Zero(size)), v_(Eigen::VectorXd::Zero(size)) {
  if (!(options.learning_rate > 0.0) || !std::isfinite(options.learning_rate))
    throw std::invalid_argument("Adam: learning rate must be positive and finite");
  if (!(options.beta1 >= 0.0 && options.beta1 < 1.0) || !(options.beta2 >= 0.0 && options.beta2 < 1.0))
    throw std::invalid_argument("Adam: betas must be in [0, 1)");
  if (!(options.epsilon > 0.0)) throw std::invalid_argument("Adam: epsilon must be positive");
}

void Adam::step(Eigen::Ref<Eigen::VectorXd> theta, const Eigen::Ref<const Eigen::VectorXd>& g) noexcept {
  const double b1 = options_.beta1, b2 = options_.beta2;
  ++t_;
  const double t = static_cast<double>(t_);
  m_.array() = b1 * m_.array() + (1.0 - b1) * g.array();
  v_.array() = b2 * v_.array() + (1.0 - b2) * g.array().square();
  // std::pow, not a running product, so the correction is a function of t alone (resume).
  const double c1 = 1.0 - std::pow(b1, t), c2 = 1.0 - std::pow(b2, t);
  theta.array() -= options_.learning_rate * (m_.array() / c1) / ((v_.array() / c2).sqrt() + options_.epsilon);
}

void Adam::restore(const Eigen::VectorXd& first_moment, const Eigen::VectorXd& second_moment,
                   std::int64_t step_count) {
  if (first_moment.size() != m_.size() || second_moment.size() != v_.size())
    throw std::invalid_argument("Adam::restore: wrong size");
  if (step_count < 0) throw std::invalid_argument("Adam::restore: negative step count");
  m_ = first_moment;
  v_ = second_moment;
  t_ = step_count;
}

}  // namespace spsarl::optim
