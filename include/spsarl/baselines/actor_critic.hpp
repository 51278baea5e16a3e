// One-step actor-critic update math (experiments/METHOD.md#actor-critic), over plain
// feature vectors: the ESN loop (actor_critic_algorithm.hpp) feeds it the shared reservoir state;
// tests feed it synthetic features (a bandit).
//
// Actor y = W_π h: a softmax over the actions (W_π = W_logits, n_actions × n_h), or a Gaussian
// per action dimension i (rows i: mean μ_i; rows n_a + i: σ_i = softplus(y) + 1e-5).
// Critic V(h) = w_v · h. Per transition (h, a, r, h'):
//   δ = r + γ V(h') · (1 − terminated) − V(h)       (the advantage)
//   critic: Adam on ∇ ½ δ² = −δ h                   (δ's target held fixed: semi-gradient)
//   actor:  RMSProp on −∇ [δ log π(a|h) + β H(π(·|h))]
// A readout bias is a constant last feature (h = [h_reservoir; 1], esn_task.hpp): the last
// column of W_π and the last entry of w_v are the biases, updated by the same optimisers.
// Both gradients use the values before either update. A truncated step bootstraps (it is not
// terminal). With `bootstrap_terminal` the terminal factor is dropped, as the authors' code did.
//
// The Gaussian entropy H (GaussianEntropy): the environment sees a = clip(x, low, high), so the
// policy is a censored Gaussian: atoms P_lo = Φ(α), P_hi = Φ(−b) at the bounds
// (α = (low − μ)/σ, b = (high − μ)/σ) and the density N(μ, σ) between them. kClipped uses its
// entropy (atoms counted discretely, the interior differentially):
//   H = −P_lo log P_lo − P_hi log P_hi + (Φ(b) − Φ(α)) (log σ + ½ log 2π + ½) − ½ (b φ(b) − α
//   φ(α)),
// which is bounded in σ (→ log 2 as σ → ∞, maximal near σ ≈ the bound width) and equals the
// Gaussian's log σ + ½ log 2πe when the bounds are many σ away. kUnclipped uses the Gaussian's
// entropy, unbounded in σ: with clipped actions the reward no longer opposes a growing σ once the
// samples saturate the bounds, and RMSProp's scale invariance turns β/σ into a constant-size
// step, so σ grows without limit (MountainCarContinuous: σ ≈ 10 after 10 episodes, ≈ 270 after
// 200; the policy then flails at ±1 and never reaches the goal). The authors' code never met
// this: their softmax before the Gaussian head kept σ ≤ softplus(1).
// kUnclipped is the default (the specified method). kClipped bounds σ but its ∂H/∂μ pulls the
// mean to the centre of the bounds; measured on MountainCarContinuous (seeds 100-109, β = 0.1)
// it keeps |μ| < 0.3 and no run solves the task (raw −36.6 against −59.6 for kUnclipped with
// 1/10 solved; β = 0: 9/10 solved), so it is an option for the lead to expose, not the default.
// The log-likelihood term always uses the unclipped sample x (an unbiased score of the latent).
#pragma once

#include <Eigen/Core>
#include <span>

#include "spsarl/optim/adam.hpp"
#include "spsarl/optim/rmsprop.hpp"
#include "spsarl/rng/keyed.hpp"

namespace spsarl::baselines {

enum class ActorKind { kSoftmax, kGaussian };

/// Which entropy the Gaussian actor's bonus β H uses (see above).
enum class GaussianEntropy { kUnclipped, kClipped };

/// Added to softplus so σ never reaches 0 (the authors' code).
inline constexpr double kMinSd = 1e-5;

struct ActorCriticOptions {
  ActorKind kind = ActorKind::kSoftmax;
  int n_actions = 2;   ///< softmax: number of actions; Gaussian: action dimension n_a
  int n_features = 1;  ///< n_h
  double discount = 0.99;
  double entropy_bonus = 0.0;  ///< β
  bool bootstrap_terminal = false;
  GaussianEntropy gaussian_entropy = GaussianEntropy::kUnclipped;  ///< the authors' formula
  optim::RmsPropOptions actor;
  optim::AdamOptions critic;
};

/// The entropy of clip(x, low, high), x ~ N(μ, σ) (formula above), and its partial derivatives.
struct ClippedEntropy {
  double value = 0.0, d_mu = 0.0, d_sd = 0.0;
};
[[nodiscard]] ClippedEntropy clipped_gaussian_entropy(double mu, double sd, double low, double high) noexcept;

class LinearActorCritic {
 public:
  /// Actor and critic readouts start at zero (set them through actor()/critic()).
  explicit LinearActorCritic(const ActorCriticOptions& options);

  [[nodiscard]] const ActorCriticOptions& options() const noexcept { return o_; }
  /// Rows of the actor readout: n_actions (softmax) or 2 · n_a (Gaussian: means, then sd inputs).
  [[nodiscard]] int actor_outputs() const noexcept { return static_cast<int>(w_pi_.rows()); }
  [[nodiscard]] Eigen::MatrixXd& actor() noexcept { return w_pi_; }
  [[nodiscard]] const Eigen::MatrixXd& actor() const noexcept { return w_pi_; }
  [[nodiscard]] Eigen::VectorXd& critic() noexcept { return w_v_; }
  [[nodiscard]] const Eigen::VectorXd& critic() const noexcept { return w_v_; }
  [[nodiscard]] optim::RmsProp& actor_optimizer() noexcept { return actor_opt_; }
  [[nodiscard]] const optim::RmsProp& actor_optimizer() const noexcept { return actor_opt_; }
  [[nodiscard]] optim::Adam& critic_optimizer() noexcept { return critic_opt_; }
  [[nodiscard]] const optim::Adam& critic_optimizer() const noexcept { return critic_opt_; }

  /// Softmax actor: samples a ~ softmax(W_π h) with the softmax head's sampler
  /// (policy::softmax_action: one stream.uniform()) and remembers (h, a) for `update`.
  int act(const Eigen::Ref<const Eigen::VectorXd>& h, rng::Stream& stream) noexcept;
  /// Gaussian actor: x_i = μ_i + σ_i · stream.normal(); `action` gets x clipped to [low, high]
  /// (what the environment sees); the log-likelihood gradient uses the unclipped x.
  void act(const Eigen::Ref<const Eigen::VectorXd>& h, std::span<const double> low,
           std::span<const double> high, rng::Stream& stream, std::span<double> action) noexcept;

  /// One update on the transition from the last `act`'s (h, a) with reward r to features h'
  /// (ignored when terminated and not bootstrap_terminal). Returns δ.
  double update(double reward, bool terminated, const Eigen::Ref<const Eigen::VectorXd>& h_next) noexcept;

  /// ∂/∂y of δ log π(a|h) + β H at the last act (tests; valid after `update` too).
  [[nodiscard]] const Eigen::VectorXd& objective_gradient() const noexcept { return grad_y_; }

 private:
  void softmax_gradient(double delta) noexcept;
  void gaussian_gradient(double delta) noexcept;

  ActorCriticOptions o_;
  Eigen::MatrixXd w_pi_;           // actor readout
  Eigen::VectorXd w_v_;            // critic readout
  optim::RmsProp actor_opt_;       // over w_pi_'s column-major entries
  optim::Adam critic_opt_;
  Eigen::VectorXd h_, y_, p_;      // features, actor outputs, softmax probabilities
  Eigen::VectorXd x_;              // Gaussian: the unclipped sample
  Eigen::VectorXd low_, high_;     // Gaussian: the action bounds of the last act
  Eigen::VectorXd grad_y_;         // ∂ objective / ∂ y
  Eigen::MatrixXd grad_w_;         // loss gradient of w_pi_
  Eigen::VectorXd grad_v_;         // loss gradient of w_v_
  int a_ = 0;
};

}  // namespace spsarl::baselines
