// Runs one work item: builds θ± from the keyed δ, derives the episode's keyed seeds, and rolls
// the policy out. Each evaluator (and each MPI rank) owns one; it holds the environment, the
// policy and the scratch θ, so running an item allocates nothing. It only runs episodes: the
// optimiser that proposes θ± belongs to the trainer and is lent to it per call.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>

#include "spsarl/config/config.hpp"
#include "spsarl/optim/spsa.hpp"
#include "spsarl/policy/rollout.hpp"
#include "spsarl/rng/keyed.hpp"
#include "spsarl/train/task_setup.hpp"
#include "spsarl/train/work_item.hpp"

namespace spsarl::train {

/// The keys of an item's episode. With common random numbers θ⁺ and θ⁻ of one direction share
/// the environment seed and the action stream, so F⁺ − F⁻ measures θ, not luck.
rng::Key episode_key(std::uint64_t run_seed, const WorkItem& item, bool common_random_numbers,
                     rng::Purpose purpose) noexcept;

class EpisodeRunner {
 public:
  explicit EpisodeRunner(const config::Config& config);

  /// Runs `item` against θ (perturbed by `spsa` for kPlus/kMinus).
  EpisodeOutcome run(const optim::Spsa& spsa, const optim::Ask& ask, const WorkItem& item,
                     const Eigen::VectorXd& theta);

 private:
  std::uint64_t seed_;
  bool crn_;
  TaskSetup task_;
  policy::Policy policy_;
  Eigen::VectorXd scratch_;
};

}  // namespace spsarl::train
