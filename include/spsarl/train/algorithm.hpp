// What the `spsarl train` command drives: SPSA (train::Trainer with an evaluator) or a baseline
// (ESN Q-learning, SARSA, actor-critic). Each exposes its full resumable state as named
// vectors, so one checkpoint format and one HDF5 schema serve every method.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

#include "spsarl/optim/blocks.hpp"
#include "spsarl/train/trainer.hpp"

namespace spsarl::train {

/// Named state vectors (θ, optimiser moments, ...): with the next iteration, all a run needs to
/// resume bit-identically (every random draw is keyed, so no RNG state is needed).
using StateVectors = std::map<std::string, Eigen::VectorXd>;

class Algorithm {
 public:
  virtual ~Algorithm() = default;
  /// Runs from next_iteration() to the configured end, reporting every iteration. During
  /// `on_iteration`, `state()` and `next_iteration()` describe the state after that iteration.
  virtual TrainResult run(TrainerObserver& observer) = 0;
  [[nodiscard]] virtual std::int64_t next_iteration() const = 0;
  [[nodiscard]] virtual const optim::BlockLayout& layout() const = 0;
  [[nodiscard]] virtual const Eigen::VectorXd& theta_initial() const = 0;
  /// The policy parameters (logged as theta_final).
  [[nodiscard]] virtual const Eigen::VectorXd& theta() const = 0;
  [[nodiscard]] virtual StateVectors state() const = 0;
  virtual void restore(std::int64_t next_iteration, const StateVectors& state) = 0;
  /// With observation normalisation, the live statistics: during `on_iteration`, those that
  /// standardised the evaluation episodes of the θ_{k+1} it reports. Null for a method without.
  [[nodiscard]] virtual const env::ObservationStats* observation_stats() const { return nullptr; }
};

/// SPSA as an Algorithm: the trainer plus the evaluator it runs its episodes on.
class SpsaAlgorithm final : public Algorithm {
 public:
  SpsaAlgorithm(Trainer trainer, Evaluator& evaluator) : trainer_(std::move(trainer)), evaluator_(evaluator) {}
  TrainResult run(TrainerObserver& observer) override { return trainer_.run(evaluator_, observer); }
  std::int64_t next_iteration() const override { return trainer_.next_iteration(); }
  const optim::BlockLayout& layout() const override { return trainer_.layout(); }
  const Eigen::VectorXd& theta_initial() const override { return trainer_.theta_initial(); }
  const Eigen::VectorXd& theta() const override { return trainer_.theta(); }
  /// θ, and with the plateau-escape rule on its state as "spsa_plateau" = [flat_streak, level]
  /// (a run without the rule writes the checkpoint it always wrote).
  StateVectors state() const override {
    StateVectors s{{"theta", trainer_.theta()}};
    if (trainer_.spsa().plateau_escape().enabled()) s.emplace(kPlateauState, optim::to_vector(trainer_.plateau_state()));
    if (trainer_.loop().normalize_observations) {
      const std::vector<double> v = trainer_.observation_stats().to_vector();
      s.emplace(kObservationStats, Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
    }
    if (trainer_.loop().max_env_steps > 0)
      s.emplace(kTrainingSteps, Eigen::VectorXd::Constant(1, static_cast<double>(trainer_.training_steps())));
    return s;
  }
  /// A checkpoint without "spsa_plateau" (the rule was off when it was written: a --force resume
  /// that turns it on) starts the rule from the zero state.
  void restore(std::int64_t next_iteration, const StateVectors& state) override {
    const auto it = state.find("theta");
    if (it == state.end()) throw std::invalid_argument("SPSA state has no 'theta'");
    optim::PlateauState plateau;
    if (const auto p = state.find(kPlateauState); p != state.end() && trainer_.spsa().plateau_escape().enabled())
      plateau = optim::plateau_state_from(p->second);
    trainer_.restore(next_iteration, it->second, plateau);
    // Without the record (normalisation was off when it was written) the statistics start empty.
    if (const auto o = state.find(kObservationStats); o != state.end() && trainer_.loop().normalize_observations)
      trainer_.restore_observation_stats(env::ObservationStats::from_vector(
          std::span<const double>(o->second.data(), static_cast<std::size_t>(o->second.size()))));
    // A budget set on resume without the count: the steps before are unknown, counted as 0.
    if (const auto t = state.find(kTrainingSteps); t != state.end() && trainer_.loop().max_env_steps > 0) {
      if (t->second.size() != 1 || !(t->second[0] >= 0) || t->second[0] != std::floor(t->second[0]))
        throw std::invalid_argument("SPSA state: 'training_steps' is not one whole number >= 0");
      trainer_.restore_training_steps(static_cast<std::int64_t>(t->second[0]));
    }
  }
  const env::ObservationStats* observation_stats() const override {
    return trainer_.loop().normalize_observations ? &trainer_.observation_stats() : nullptr;
  }
  static constexpr const char* kPlateauState = "spsa_plateau";
  /// The steps of the training episodes so far (with run.max_env_steps).
  static constexpr const char* kTrainingSteps = "training_steps";
  /// Observation normalisation's statistics: count, means, sums of squared deviations.
  static constexpr const char* kObservationStats = "observation_stats";

 private:
  Trainer trainer_;
  Evaluator& evaluator_;
};

}  // namespace spsarl::train
