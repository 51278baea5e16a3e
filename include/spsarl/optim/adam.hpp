// Adam (Kingma & Ba 2015) with bias correction, in PyTorch's form, for the critic of the
// actor-critic baseline.
//
//   t ← t + 1,  m ← β1 m + (1 − β1) g,  v ← β2 v + (1 − β2) g²,
//   θ ← θ − lr · (m / (1 − β1^t)) / (√(v / (1 − β2^t)) + ε)
//
// The optimiser minimises (pass the gradient of a loss).
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace spsarl::optim {

struct AdamOptions {
  double learning_rate = 1e-3;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
};

class Adam {
 public:
  /// Zero moments and step count for `size` parameters. Throws std::invalid_argument on a bad
  /// option.
  Adam(const AdamOptions& options, Eigen::Index size);

  /// One step on θ with gradient g (same size as θ; not checked per call). Allocates nothing.
  void step(Eigen::Ref<Eigen::VectorXd> theta, const Eigen::Ref<const Eigen::VectorXd>& g) noexcept;

  [[nodiscard]] const AdamOptions& options() const noexcept { return options_; }
  [[nodiscard]] const Eigen::VectorXd& first_moment() const noexcept { return m_; }
  [[nodiscard]] const Eigen::VectorXd& second_moment() const noexcept { return v_; }
  [[nodiscard]] std::int64_t step_count() const noexcept { return t_; }
  /// Sets m, v and t (resume). Throws std::invalid_argument on wrong sizes or t < 0.
  void restore(const Eigen::VectorXd& first_moment, const Eigen::VectorXd& second_moment,
               std::int64_t step_count);

 private:
  AdamOptions options_;
  Eigen::VectorXd m_, v_;
  std::int64_t t_ = 0;
};

}  // namespace spsarl::optim
