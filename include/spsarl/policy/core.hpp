// The recurrent core of a policy: what maps the filtered observation s_t to the head's input
// y_t. Every policy type (policy_type.hpp) is one Core; the head, the rollout and the optimiser
// see only this interface and the flat θ its layout describes.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <span>

namespace spsarl::policy {

/// One instance per thread: it owns its weights (θ rounded to the core's storage) and its state.
/// The rollout calls step() once per environment step through this interface (one virtual call;
/// the ESN, the paper's policy, is a `final` type the rollout calls directly).
class Core {
 public:
  virtual ~Core() = default;

  [[nodiscard]] virtual int n_inputs() const noexcept = 0;   ///< size of s_t
  [[nodiscard]] virtual int n_outputs() const noexcept = 0;  ///< size of y_t (head_outputs)
  /// Size of θ (= optim::layout_size(policy_layout(config))).
  [[nodiscard]] virtual Eigen::Index theta_size() const noexcept = 0;

  /// Loads θ. Throws std::invalid_argument on a wrong size. Once per episode; allocates nothing.
  virtual void set_theta(std::span<const double> theta) = 0;
  /// The state of an episode start (zero for every type).
  virtual void reset() noexcept = 0;
  /// One step with input s_t (n_inputs() values, else std::invalid_argument): returns y_t, valid
  /// until the next call. Allocates nothing.
  virtual std::span<const double> step(std::span<const double> input) = 0;
  /// The features y_t is read out from after the last step (the ESN's h_t, a GRU's last layer's
  /// h_t, a linear policy's s_t). The baselines learn their own readouts on them.
  [[nodiscard]] virtual std::span<const double> features() const noexcept = 0;
};

}  // namespace spsarl::policy
