// The steps of `spsarl evaluate` (private to src/run): checks and loading (evaluate.cpp), the
// θ chosen (evaluate_theta.cpp), the episodes (evaluate_episodes.cpp).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "spsarl/baselines/policy_theta.hpp"
#include "spsarl/config/config.hpp"
#include "spsarl/policy/rollout.hpp"
#include "spsarl/run/evaluate.hpp"
#include "spsarl/runlog/run_log.hpp"

namespace spsarl::run::detail {

/// One log, checked and ready to run: its config and the ESN θ to act with.
struct EvaluationPlan {
  std::filesystem::path path;
  config::Config config;
  baselines::ActingPolicy policy;    ///< the ESN θ, and a baseline's readout
  Eigen::VectorXd logged_reservoir;  ///< W_s, W_h of the log's theta_initial: the rebuilt θ_0 must match
  io::EvaluatedRun run;              ///< identity filled; results empty
  /// Values one recorded step can hold (agent input, observation, state, action, reward): the
  /// bound behind the --trajectories size check.
  std::uint64_t step_values = 0;
  /// The standardisation of the chosen θ's inputs, per kept component, when it is not the
  /// filter's own: observation normalisation's (none for theta_initial, which iteration 0 ran with
  /// the filter's), or a linear-policy file's.
  struct Standardisation {
    std::vector<double> mean, sd;
  };
  std::optional<Standardisation> standardisation;
  bool clip_actions = true;  ///< false for a linear-policy file of ARS's convention
};

/// The plan of one run log (every check of the log, its θ and its config done).
EvaluationPlan plan_for(const std::filesystem::path& path, io::RunContents log, const EvaluateOptions& o);

/// The plan of `evaluate --linear-policy FILE --env ID`: a config of the `linear` type on the
/// full observation, θ = [W | b] and the file's standardisation.
EvaluationPlan linear_policy_plan(const EvaluateOptions& o);

/// The θ of `log` that `theta` (--theta: initial, final or best) names, after the checks that it
/// exists and (best) is the θ of the log's best eval_return; sets `r`'s theta_iteration and best.
/// Throws std::runtime_error naming the log, the reason and the alternative.
const Eigen::VectorXd& chosen_theta(const io::RunContents& log, const std::string& theta,
                                    const std::filesystem::path& path, io::EvaluatedRun& r);

/// With observation normalisation (and `theta` final or best), the standardisation the chosen θ
/// was evaluated with in training: the statistics of theta_final (the log's observation_stats
/// vector) or of θ_best (theta_best_observation_stats), with the config's sd floor. None for
/// theta_initial, a run without normalisation, or statistics of fewer than two observations.
/// `kept`: the components the run's observation filter keeps, which the statistics must have.
/// Call after chosen_theta. Throws std::runtime_error if the statistics are missing or invalid.
std::optional<EvaluationPlan::Standardisation> chosen_standardisation(const io::RunContents& log,
                                                                      const config::Config& c, const std::string& theta,
                                                                      const std::filesystem::path& path, int kept);

/// The groups (task, method, variant, grid point) of a directory's plans, statistics not yet
/// filled; `dir` is the directory, whose manifest.json (if any) gives the grid points.
std::vector<EvaluationGroup> group_plans(const std::filesystem::path& dir, const std::vector<EvaluationPlan>& plans);

/// Fills each group's statistics from the evaluated runs.
void summarise_groups(std::vector<EvaluationGroup>& groups, const std::vector<io::EvaluatedRun>& runs);

/// Runs the plan's K episodes (split over `comm`'s ranks if given) and fills its results.
void run_episodes(EvaluationPlan& plan, const EvaluateOptions& o, policy::ActionMode mode, dist::Communicator* comm);

}  // namespace spsarl::run::detail
