// The seam between the optimiser and whoever runs episodes (libcmaes' ask/evaluate/tell split).
//
// The trainer hands a batch of work items, the current θ and its optimiser (const: an evaluator
// only asks it for θ±); an evaluator fills one outcome per item, in item order. SerialEvaluator runs them here; dist::MpiEvaluator spreads them over
// ranks. Both must give bit-identical outcomes.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <span>

#include "spsarl/optim/spsa.hpp"
#include "spsarl/train/episode_runner.hpp"
#include "spsarl/train/work_item.hpp"

namespace spsarl::train {

class Evaluator {
 public:
  virtual ~Evaluator() = default;
  /// Runs every item against θ (perturbed as the item says, using `ask` for c_k and δ).
  virtual void evaluate(const optim::Spsa& spsa, const optim::Ask& ask, std::span<const WorkItem> items,
                        const Eigen::VectorXd& theta, std::span<EpisodeOutcome> out) = 0;
};

/// Runs every item in this process, in order.
class SerialEvaluator final : public Evaluator {
 public:
  explicit SerialEvaluator(const RunnerSpec& spec) : runner_(spec) {}
  void evaluate(const optim::Spsa& spsa, const optim::Ask& ask, std::span<const WorkItem> items,
                const Eigen::VectorXd& theta, std::span<EpisodeOutcome> out) override;

 private:
  EpisodeRunner runner_;
};

}  // namespace spsarl::train
