// The baselines' shared iteration loop.
#include "spsarl/baselines/episodic_loop.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <limits>

namespace spsarl::baselines {

std::string readout_problem(const char* what, const Eigen::Ref<const Eigen::MatrixXd>& w,
                            double max_norm) {
  if (!w.allFinite()) return fmt::format("{} is not finite", what);
  const double norm = w.norm();
  if (norm > max_norm)
    return fmt::format("{}'s norm {:.3g} exceeds baseline.max_readout_norm = {:g}", what, norm,
                       max_norm);
  return {};
}

train::TrainResult run_episodic(std::int64_t& next_k, std::int64_t iterations, const Eigen::VectorXd& theta,
                                train::TrainerObserver& observer, const EpisodicSteps& steps) {
  const auto t0 = std::chrono::steady_clock::now();
  auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  for (std::int64_t k = next_k; k < iterations; ++k) {
    const TrainingEpisode ep = steps.train(k);
    train::IterationStats s{.iteration = k,
                            .l_k = steps.learning_rate,
                            .c_k = 0.0,
                            .f_plus = ep.total_reward,  // the training episode's return
                            .f_minus = std::numeric_limits<double>::quiet_NaN(),  // no second episode
                            .active_block = -1,
                            .gradient_norm = ep.td_error_norm};
    s.episode_steps = ep.steps;
    std::string problem =
        std::isfinite(ep.td_error_norm) ? steps.check() : "the TD error is not finite";
    if (!problem.empty()) {
      s.eval_return = std::numeric_limits<double>::quiet_NaN();
      s.wall_time = seconds();
      observer.on_iteration(s, k,
                            theta);  // θ of the last healthy state: iteration k did not happen
      return {train::RunStatus::kDiverged, fmt::format("iteration {}: {}", k, problem), k};
    }
    const EsnTask::Evaluation ev = steps.evaluate(k);
    s.eval_return = ev.mean_return;
    s.eval_steps = ev.steps;
    s.episode_steps += ev.steps;
    s.wall_time = seconds();
    next_k = k + 1;
    observer.on_iteration(s, next_k, theta);
    if (observer.should_stop() && next_k < iterations)
      return {train::RunStatus::kStopped, fmt::format("stopped before iteration {}", next_k), next_k};
  }
  return {train::RunStatus::kCompleted, "", next_k};
}

}  // namespace spsarl::baselines
