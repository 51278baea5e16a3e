// Runs one work item: builds θ± from the keyed δ, derives the episode's keyed seeds, and rolls
// the policy out. Each evaluator (and each MPI rank) owns one; it holds the environment, the
// policy and the scratch θ, so running an item allocates nothing.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>

#include "spsarl/config/config.hpp"
#include "spsarl/env/env.hpp"
#include "spsarl/env/observation_filter.hpp"
#include "spsarl/optim/blocks.hpp"
#include "spsarl/optim/spsa.hpp"
#include "spsarl/policy/esn.hpp"
#include "spsarl/policy/rollout.hpp"
#include "spsarl/rng/keyed.hpp"
#include "spsarl/train/work_item.hpp"

namespace spsarl::train {

/// The ESN configuration a run config describes, sized for its environment.
policy::EsnConfig esn_config(const config::Config& config, const env::Env& env);
/// The SPSA options a run config describes.
optim::SpsaOptions spsa_options(const config::Config& config);

/// The keys of an item's episode. With common random numbers θ⁺ and θ⁻ of one direction share
/// the environment seed and the action stream, so F⁺ − F⁻ measures θ, not luck.
rng::Key episode_key(std::uint64_t run_seed, const WorkItem& item, bool common_random_numbers,
                     rng::Purpose purpose) noexcept;

class EpisodeRunner {
 public:
  explicit EpisodeRunner(const config::Config& config);

  /// Runs `item` against θ (perturbed for kPlus/kMinus).
  EpisodeOutcome run(const optim::Ask& ask, const WorkItem& item, const Eigen::VectorXd& theta);

  const optim::Spsa& spsa() const noexcept { return *spsa_; }
  const optim::BlockLayout& layout() const noexcept { return layout_; }
  const Eigen::VectorXd& theta_initial() const noexcept { return theta0_; }
  env::Env& environment() noexcept { return *env_; }
  const env::ObservationFilter& filter() const noexcept { return *filter_; }
  policy::EsnPolicy& policy() noexcept { return *policy_; }

 private:
  std::uint64_t seed_;
  bool crn_;
  std::unique_ptr<env::Env> env_;
  std::unique_ptr<env::ObservationFilter> filter_;
  policy::EsnConfig esn_;
  optim::BlockLayout layout_;
  Eigen::VectorXd theta0_;
  std::unique_ptr<optim::Spsa> spsa_;
  std::unique_ptr<policy::EsnPolicy> policy_;
  Eigen::VectorXd scratch_;
};

}  // namespace spsarl::train
