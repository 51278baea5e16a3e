// One-step actor-critic, two ESNs sharing W_s and W_h (experiments/METHOD.md#actor-critic; Fig. 3a,
// as in the authors' code) as a train::Algorithm. Sharing the reservoir makes the two ESNs one
// reservoir (θ_0's W_s, W_h, fixed) with two linear readouts: the actor W_π and the critic w_v,
// updated every step by actor_critic.hpp (RMSProp for the actor, Adam for the critic).
//
// Per iteration k: one training episode (keys training_key(seed, k, ·): kEnvReset, and one
// kAction stream for the actor's samples), then the evaluation episodes of the stochastic
// policy, keyed as SPSA keys its kEvaluation items, run by the config's head on y = W_π x
// (esn_task.hpp). (The Gaussian head there uses σ = softplus(y), without the 1e-5 floor of
// training: a difference of 1e-5 in σ.)
//
// Initialisation: a softmax actor starts from θ_0's W_a (so the actor ESN is the SPSA runs' θ_0;
// with Table 1's output scaling 1e-5 that is practically zero); a Gaussian actor starts at zero
// (mean and sd readouts zero-initialised as in the authors' code: σ = softplus(0) + 1e-5 ≈ 0.69);
// the critic starts at zero.
//
// Terminal states: V(terminal) = 0 by default. The authors' code bootstrapped through them
// (δ = r + γ V(h') − V(h) on the terminal step too); baseline.bootstrap_terminal = true does that.
//
// θ (layout): softmax: W_s, W_h, W_logits (n_actions × n_h), W_v (1 × n_h); Gaussian: W_s, W_h,
// W_mu (n_a × n_h), W_sd (n_a × n_h, pre-softplus), W_v (1 × n_h). With baseline.readout_bias
// each readout block is followed by its bias column: b_logits (n_actions × 1), b_mu and b_sd
// (n_a × 1), b_v (1 × 1). The learner holds each readout as [W | b] over the features [h; 1].
// state(): "theta", plus "actor_rmsprop_v" (RMSProp squares over the learner's W_π column-major,
// W_π = [W_mu; W_sd] stacked for Gaussian, the bias column last), "critic_adam_m",
// "critic_adam_v" (over [w_v; b_v]) and "critic_adam_t" (the step count, one entry).
#pragma once

#include <Eigen/Core>

#include "spsarl/baselines/actor_critic.hpp"
#include "spsarl/baselines/episodic_loop.hpp"
#include "spsarl/baselines/esn_task.hpp"
#include "spsarl/config/config.hpp"
#include "spsarl/train/algorithm.hpp"

namespace spsarl::baselines {

class ActorCriticAlgorithm final : public train::Algorithm {
 public:
  /// Actor-critic (run.method "actor_critic") on the task of `spec`, whose head must be softmax
  /// or gaussian. Throws std::invalid_argument otherwise.
  explicit ActorCriticAlgorithm(BaselineSpec spec);

  train::TrainResult run(train::TrainerObserver& observer) override;
  [[nodiscard]] std::int64_t next_iteration() const override { return next_k_; }
  [[nodiscard]] const optim::BlockLayout& layout() const override { return layout_; }
  [[nodiscard]] const Eigen::VectorXd& theta_initial() const override { return theta0_; }
  [[nodiscard]] const Eigen::VectorXd& theta() const override { return theta_; }
  [[nodiscard]] train::StateVectors state() const override;
  void restore(std::int64_t next_iteration, const train::StateVectors& state) override;

  [[nodiscard]] const LinearActorCritic& learner() const noexcept { return ac_; }

 private:
  TrainingEpisode train_episode(std::int64_t k);
  template <class Visit>
  void for_each_part(Visit&& visit);  // (θ block, the readout part it holds), in layout order
  void sync_theta();                  // θ ← the learner's readouts
  void load_theta();  // the learner's readouts ← θ

  config::BaselineSection baseline_;
  std::int64_t iterations_;
  EsnTask task_;
  bool gaussian_;
  optim::BlockLayout layout_;
  Eigen::VectorXd theta0_, theta_;
  LinearActorCritic ac_;
  Eigen::VectorXd h_next_;      // copy of h' (the reservoir overwrites its state)
  Eigen::VectorXd action_;      // the Gaussian head's action, env action_dim() values (else empty)
  std::int64_t next_k_ = 0;
};

}  // namespace spsarl::baselines
