// A readout in double on the reservoir state: y = W x with x = h, or x = [h; 1] with a bias (W's
// last column is then b). The baselines learn and act with it (baselines/esn_task.hpp), and
// `spsarl evaluate` acts with it on a baseline's θ, so both compute a baseline's actions through
// this one product (policy::run_episode with RolloutOptions::readout).
#pragma once

#include <Eigen/Core>
#include <span>

namespace spsarl::policy {

class LinearReadout {
 public:
  /// `w` is n_outputs × (n_h + bias). Allocates x and y once; apply allocates nothing.
  /// Throws std::invalid_argument if `w` has no column for the state (n_h < 1).
  LinearReadout(Eigen::MatrixXd w, bool bias);

  /// Replaces W by `w` of the same shape (std::invalid_argument otherwise); no allocation.
  void set_weights(const Eigen::Ref<const Eigen::MatrixXd>& w);

  [[nodiscard]] bool bias() const noexcept { return bias_; }
  [[nodiscard]] const Eigen::MatrixXd& weights() const noexcept { return w_; }
  [[nodiscard]] int n_outputs() const noexcept { return static_cast<int>(w_.rows()); }
  /// n_h, the size of the state the readout takes.
  [[nodiscard]] int n_state() const noexcept {
    return static_cast<int>(w_.cols()) - (bias_ ? 1 : 0);
  }

  /// y = W [h; 1] (or W h), valid until the next call. `h` must have n_state() entries.
  std::span<const double> apply(std::span<const double> h) noexcept;

 private:
  Eigen::MatrixXd w_;
  bool bias_;
  Eigen::VectorXd x_;  // [h; 1]: the 1 is set once and stays in the last entry
  Eigen::VectorXd y_;
};

}  // namespace spsarl::policy
