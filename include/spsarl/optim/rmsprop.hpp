// RMSProp (Tieleman & Hinton 2012) in PyTorch's form, for the actor of the actor-critic baseline.
//
//   v ← α v + (1 − α) g²,   θ ← θ − lr · g / (√v + ε)
//
// (no momentum, not centred: torch.optim.RMSprop's defaults). The optimiser minimises: pass the
// gradient of a loss, or the negated gradient of an objective to ascend.
#pragma once

#include <Eigen/Core>

namespace spsarl::optim {

struct RmsPropOptions {
  double learning_rate = 1e-2;
  double decay = 0.99;  ///< α
  double epsilon = 1e-8;
};

class RmsProp {
 public:
  /// Zero squares for `size` parameters. Throws std::invalid_argument on a bad option.
  RmsProp(const RmsPropOptions& options, Eigen::Index size);

  /// One step on θ with gradient g (same size as θ; not checked per call). Allocates nothing.
  void step(Eigen::Ref<Eigen::VectorXd> theta, const Eigen::Ref<const Eigen::VectorXd>& g) noexcept;

  [[nodiscard]] const RmsPropOptions& options() const noexcept { return options_; }
  /// The running mean of squared gradients v (the resumable state).
  [[nodiscard]] const Eigen::VectorXd& square_average() const noexcept { return v_; }
  /// Sets v (resume). Throws std::invalid_argument on a wrong size.
  void restore(const Eigen::VectorXd& square_average);

 private:
  RmsPropOptions options_;
  Eigen::VectorXd v_;
};

}  // namespace spsarl::optim
