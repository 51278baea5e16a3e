// What the baselines share with the SPSA runs of the same config: the environment and its
// observation filter, the ESN initialised exactly as SPSA initialises it (train::esn_config +
// policy::initial_theta with the run seed), the keyed episode seeds, and the evaluation protocol
// (the episodes SPSA logs as its work items of sign kEvaluation, with the config's head).
//
// Precision: training and evaluation both compute the readout y = W x in double from the float
// reservoir state, so the evaluated policy is exactly the trained one. (Before the readout bias
// existed, evaluation ran the ESN's float readout on [W_s, W_h, W]: the same policy up to a
// rounding of ~1e-7 in y.)
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>

#include "spsarl/config/config.hpp"
#include "spsarl/env/env.hpp"
#include "spsarl/env/env_error.hpp"
#include "spsarl/env/observation_filter.hpp"
#include "spsarl/optim/blocks.hpp"
#include "spsarl/policy/esn.hpp"
#include "spsarl/policy/linear_readout.hpp"
#include "spsarl/policy/rollout.hpp"
#include "spsarl/rng/keyed.hpp"
#include "spsarl/train/task_setup.hpp"

namespace spsarl::baselines {

/// The `sign` coordinate of a baseline's training episode keys. SPSA uses 0 (θ⁺), 1 (θ⁻) and
/// 2 (evaluation); training episodes of a baseline get their own value, so their seeds and
/// streams are disjoint from the evaluation episodes'.
inline constexpr std::uint64_t kTrainingSign = 3;

/// Key of the training episode of iteration k for `purpose` (kEnvReset, kExplore, kAction).
[[nodiscard]] constexpr rng::Key training_key(std::uint64_t run_seed, std::int64_t k, rng::Purpose purpose) noexcept {
  return rng::Key{.run_seed = run_seed, .purpose = purpose, .iteration = static_cast<std::uint64_t>(k),
                  .direction = 0, .sign = kTrainingSign, .episode = 0};
}

/// What EsnTask takes from a run config besides its task (run::baseline_spec translates it).
struct EsnTaskOptions {
  std::uint64_t run_seed = 0;          ///< run.seed: keys θ_0 (in the task) and every episode
  bool common_random_numbers = false;  ///< spsa.common_random_numbers: the evaluation items' keys
  bool readout_bias = false;           ///< baseline.readout_bias
  int evaluation_episodes = 1;         ///< spsa.evaluation_episodes
};

/// Everything a baseline algorithm is built from: the task (as SPSA's runners build it), the
/// options above, the [baseline] section and the iteration count.
struct BaselineSpec {
  train::TaskSetup task;
  EsnTaskOptions task_options;
  config::BaselineSection baseline;
  std::int64_t iterations = 0;
};

class EsnTask {
 public:
  /// Throws std::invalid_argument unless the head is greedy, softmax or gaussian.
  EsnTask(train::TaskSetup task, const EsnTaskOptions& options);

  /// run.seed, which keys every training and evaluation episode.
  [[nodiscard]] std::uint64_t run_seed() const noexcept { return seed_; }
  /// The policy head (the baselines act greedily, by softmax or by a Gaussian).
  [[nodiscard]] policy::HeadKind head() const noexcept { return task_.head; }

  [[nodiscard]] env::Env& environment() noexcept { return *task_.env; }
  [[nodiscard]] const env::ObservationFilter& filter() const noexcept { return *task_.filter; }
  [[nodiscard]] const policy::EsnConfig& esn_config() const noexcept { return task_.policy.esn; }
  /// θ_0 of the SPSA run of this config: [W_s, W_h, W_a] (policy::esn_layout).
  [[nodiscard]] const Eigen::VectorXd& esn_theta_initial() const noexcept { return task_.theta_initial; }
  /// n_h, the reservoir units.
  [[nodiscard]] int reservoir_units() const noexcept { return task_.policy.esn.reservoir_size; }
  /// Whether the readouts have a bias (baseline.readout_bias): the features end with a constant 1.
  [[nodiscard]] bool bias() const noexcept { return bias_; }
  /// Size of the readouts' input x: n_h, plus 1 with a bias (x = [h; 1], so W x = W_h-part h + b).
  [[nodiscard]] int n_features() const noexcept {
    return task_.policy.esn.reservoir_size + (bias_ ? 1 : 0);
  }
  /// W_s and W_h of θ_0 (the fixed reservoir), as the first blocks of a flat vector.
  [[nodiscard]] Eigen::Index reservoir_size_in_theta() const noexcept { return reservoir_params_; }

  /// Zeroes the reservoir, resets the environment with `env_seed` and feeds the first
  /// observation; returns the features x_0 (valid until the next call).
  Eigen::Map<const Eigen::VectorXd> begin_episode(std::uint64_t env_seed);
  /// Feeds the environment's current observation to the reservoir; returns x_t = h_t (or [h_t; 1]).
  Eigen::Map<const Eigen::VectorXd> advance();
  /// One step of the episode begun by begin_episode. What the environment throws, a NaN or
  /// infinite observation or reward, is an env::EnvError naming the step and the episode's
  /// seed; an observation outside the bounds is warned about once (env_error.hpp).
  env::StepResult step(int action);
  env::StepResult step(std::span<const double> action);

  /// Mean return and total steps of iteration k's evaluation episodes of the policy whose head
  /// input is y = readout · x (n_outputs × n_features: [W | b] with a bias), with the config's
  /// head, keyed as SPSA keys its kEvaluation items, rolled out by policy::run_loaded_episode
  /// with that readout (as `spsarl evaluate` acts on a baseline's θ). A non-finite y ends the
  /// episode with a NaN return.
  struct Evaluation {
    double mean_return = 0.0;
    std::int64_t steps = 0;
  };
  Evaluation evaluate(std::int64_t k, const Eigen::MatrixXd& readout);

 private:
  std::uint64_t seed_;
  bool crn_;
  bool bias_;
  int evaluation_episodes_;
  train::TaskSetup task_;  // built exactly as SPSA's episode runners build theirs
  Eigen::Index reservoir_params_;
  env::ObservationCheck check_;  // of task_.env
  std::uint64_t episode_seed_ = 0;
  int episode_steps_ = 0;
  // The reservoir with the config's head and the step buffers, sized once (the evaluation rollout
  // and advance() share them); its float readout (θ_0's W_a) is computed but never used.
  policy::Policy policy_;
  Eigen::VectorXd x_;  // features [h; 1] (the 1 only with a bias)
  policy::LinearReadout eval_readout_;  // the evaluated readout, copied in by evaluate
};

/// Writes matrix `m` into block `block` of θ (column-major, as optim/blocks.hpp lays it out).
/// Throws std::logic_error on a shape mismatch.
void copy_block(const optim::BlockLayout& layout, std::size_t block, const Eigen::Ref<const Eigen::MatrixXd>& m,
                Eigen::VectorXd& theta);

}  // namespace spsarl::baselines
