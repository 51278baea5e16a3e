// The iteration loop every baseline shares: one training episode, a divergence check, the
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
  std::function<bool()> finite;                             ///< are the learner's weights finite?
  std::function<EsnTask::Evaluation(std::int64_t k)> evaluate;  ///< sync θ, run the evaluation
  std::string diverged;                                     ///< what is not finite, for the status
};

/// Runs iterations next_k .. iterations-1. `next_k` is advanced after each completed iteration,
/// so during `on_iteration` the algorithm's state is the state to resume from; `theta` is what
/// the observer sees as θ_{k+1}.
train::TrainResult run_episodic(std::int64_t& next_k, std::int64_t iterations, const Eigen::VectorXd& theta,
                                train::TrainerObserver& observer, const EpisodicSteps& steps);

}  // namespace spsarl::baselines
