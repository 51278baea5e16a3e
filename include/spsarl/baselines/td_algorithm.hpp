// ESN Q-learning, SARSA (experiments/METHOD.md#q-learning-and-sarsa; Fig. 3a output_q/_sarsa) as a
// train::Algorithm: the reservoir of the SPSA run's θ_0 stays fixed, a linear readout W_q is
// trained by semi-gradient TD(0) with SGD (td.hpp) on ε-greedy training episodes.
//
// Per iteration k: one training episode (ε = epsilon_at(k), keys training_key(seed, k, ·):
// kEnvReset for the start state, one kExplore stream for every ε-greedy draw of the episode),
// then the evaluation episodes of the greedy policy argmax_a Q(h, a), i.e. the greedy head on
// θ = [W_s, W_h, W_q], exactly as SPSA evaluates θ_{k+1}.
//
// θ (layout): W_s (n_h × n_in), W_h (n_h × n_h), W_q (n_actions × n_h), then with
// baseline.readout_bias the bias b_q (n_actions × 1): Q(h, ·) = W_q h + b_q. Without the bias θ
// is esn_layout with the readout block renamed (a valid greedy ESN θ); with it, its first three
// blocks are. state(): {"theta"}: W_q and b_q are the only learnt state (SGD has no moments; ε is
// a function of k). Training and evaluation compute Q in double from the float reservoir state.
#pragma once

#include <Eigen/Core>

#include "spsarl/baselines/episodic_loop.hpp"
#include "spsarl/baselines/esn_task.hpp"
#include "spsarl/baselines/td.hpp"
#include "spsarl/config/config.hpp"
#include "spsarl/train/algorithm.hpp"

namespace spsarl::baselines {

class TdAlgorithm final : public train::Algorithm {
 public:
  /// Q-learning or SARSA (run.method "q" or "sarsa") on the task of `spec`.
  TdAlgorithm(TdRule rule, BaselineSpec spec);

  train::TrainResult run(train::TrainerObserver& observer) override;
  [[nodiscard]] std::int64_t next_iteration() const override { return next_k_; }
  [[nodiscard]] const optim::BlockLayout& layout() const override { return layout_; }
  [[nodiscard]] const Eigen::VectorXd& theta_initial() const override { return theta0_; }
  [[nodiscard]] const Eigen::VectorXd& theta() const override { return theta_; }
  [[nodiscard]] train::StateVectors state() const override { return {{"theta", theta_}}; }
  void restore(std::int64_t next_iteration, const train::StateVectors& state) override;

  /// The learner (tests).
  [[nodiscard]] const LinearTd& learner() const noexcept { return td_; }

 private:
  TrainingEpisode train_episode(std::int64_t k);
  void sync_theta();    // θ's W_q (and b_q) blocks ← the learner's weights
  void load_weights();  // the learner's weights ← θ's W_q (and b_q) blocks

  config::BaselineSection baseline_;
  std::int64_t iterations_;
  EsnTask task_;
  optim::BlockLayout layout_;
  Eigen::VectorXd theta0_, theta_;
  LinearTd td_;
  std::int64_t next_k_ = 0;
};

}  // namespace spsarl::baselines
