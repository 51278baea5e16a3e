// The iteration loop every baseline shares: one training episode, a divergence check (a
// non-finite TD error, or a readout that is not finite or whose norm passed
// baseline.max_readout_norm: the run stops as diverged, θ of the previous iteration kept), the
// evaluation episode of the updated policy, then the observer, exactly as SPSA's iterations
// are logged (one row per iteration, the same evaluation protocol).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>

#include "spsarl/baselines/esn_task.hpp"
#include "spsarl/train/trainer.hpp"

namespace spsarl::baselines {

/// What one training episode of a baseline reports.
struct TrainingEpisode {
  double total_reward = 0.0;
  std::int64_t steps = 0;
  double td_error_norm = 0.0;  ///< √Σ δ² over the episode
};

/// The learner-specific parts of an iteration.
struct EpisodicSteps {
  double learning_rate = 0.0;                               ///< logged as l_k
  std::function<TrainingEpisode(std::int64_t k)> train;     ///< one training episode of iteration k
  /// After the training episode: empty if the learner is healthy, else what diverged (see
  /// readout_problem), for the status message.
  std::function<std::string()> check;
  std::function<EsnTask::Evaluation(std::int64_t k)> evaluate;  ///< sync θ, run the evaluation
};

/// Empty if readout `w` (named `what`, e.g. "the Q readout") is finite with a Frobenius norm of
/// at most `max_norm` (baseline.max_readout_norm), else the reason, e.g. "the Q readout's norm
/// 3.1e+04 exceeds baseline.max_readout_norm = 1e+04" (experiments/METHOD.md#readout-divergence).
[[nodiscard]] std::string readout_problem(const char* what,
                                          const Eigen::Ref<const Eigen::MatrixXd>& w,
                                          double max_norm);

/// Runs iterations next_k .. iterations-1. `next_k` is advanced after each completed iteration,
/// so during `on_iteration` the algorithm's state is the state to resume from; `theta` is what
/// the observer sees as θ_{k+1}.
train::TrainResult run_episodic(std::int64_t& next_k, std::int64_t iterations, const Eigen::VectorXd& theta,
                                train::TrainerObserver& observer, const EpisodicSteps& steps);

}  // namespace spsarl::baselines
