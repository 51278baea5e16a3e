// The steps of `spsarl evaluate` (private to src/run): checks and loading (evaluate.cpp), the
// episodes (evaluate_episodes.cpp) and the config of a log.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "spsarl/config/config.hpp"
#include "spsarl/io/run_log.hpp"
#include "spsarl/policy/rollout.hpp"
#include "spsarl/run/evaluate.hpp"

namespace spsarl::run::detail {

/// The config a run was trained with, rebuilt from its log (text and resolved keys, checked
/// against its hash), then `sets` applied.
config::Config config_from_log(const io::RunContents& log, const std::filesystem::path& path,
                               const std::vector<std::string>& sets);

/// One log, checked and ready to run: its config and the ESN θ to act with.
struct EvaluationPlan {
  std::filesystem::path path;
  config::Config config;
  Eigen::VectorXd policy_theta;
  Eigen::VectorXd logged_reservoir;  ///< W_s, W_h of the log's theta_initial: the rebuilt θ_0 must match
  io::EvaluatedRun run;  ///< identity filled; results empty
};

/// Runs the plan's K episodes (split over `comm`'s ranks if given) and fills its results.
void run_episodes(EvaluationPlan& plan, const EvaluateOptions& o, policy::ActionMode mode, dist::Communicator* comm);

}  // namespace spsarl::run::detail
