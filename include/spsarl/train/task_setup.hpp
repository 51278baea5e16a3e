// The task a run config describes, built in one place for everyone who needs it: the SPSA
// trainer (θ_0 and its layout), each episode runner (one per evaluator or rank) and the
// baselines (baselines::EsnTask). They all initialise the policy identically from the run seed.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "spsarl/config/config.hpp"
#include "spsarl/env/env.hpp"
#include "spsarl/env/observation_filter.hpp"
#include "spsarl/optim/blocks.hpp"
#include "spsarl/optim/spsa.hpp"
#include "spsarl/policy/esn.hpp"
#include "spsarl/policy/head.hpp"
#include "spsarl/policy/policy_type.hpp"
#include "spsarl/train/episode_runner.hpp"
#include "spsarl/train/trainer.hpp"

namespace spsarl::train {

struct TaskSetup {
  std::unique_ptr<env::Env> env;
  std::unique_ptr<env::ObservationFilter> filter;
  policy::PolicyConfig policy;    ///< the core, sized for env, filter and head
  policy::HeadKind head = policy::HeadKind::kGreedy;
  optim::BlockLayout layout;      ///< policy::policy_layout (the ESN's [W_s, W_h, W_a])
  Eigen::VectorXd theta_initial;  ///< θ_0, keyed by the run seed (policy::policy_initial_theta)
};

/// Builds the environment, its observation filter, the policy sized for both, and θ_0.
[[nodiscard]] TaskSetup make_task_setup(const config::Config& config);

/// The policy configuration a run config describes, sized for its environment.
[[nodiscard]] policy::PolicyConfig policy_config(const config::Config& config, const env::Env& env);
/// Its first (for the baselines: only) reservoir.
[[nodiscard]] policy::EsnConfig esn_config(const config::Config& config, const env::Env& env);
/// The SPSA options a run config describes.
[[nodiscard]] optim::SpsaOptions spsa_options(const config::Config& config);
/// Its loop: iterations, directions and episodes.
[[nodiscard]] LoopOptions loop_options(const config::Config& config);
/// What each episode runner of the task needs (the policy sized as `task` sized it).
[[nodiscard]] RunnerSpec runner_spec(const config::Config& config, const TaskSetup& task);
/// The same without a TaskSetup (no θ_0 is built): for evaluators made apart from a trainer.
[[nodiscard]] RunnerSpec runner_spec(const config::Config& config);
/// The SPSA trainer of `task` (its layout and θ_0; the config's SPSA and loop options).
[[nodiscard]] Trainer make_trainer(const config::Config& config, TaskSetup task);
/// make_trainer(config, make_task_setup(config)).
[[nodiscard]] Trainer make_trainer(const config::Config& config);

}  // namespace spsarl::train
