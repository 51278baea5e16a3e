// run.method → the algorithm a run trains: SPSA (train::Trainer over a serial or an MPI
// evaluator) or a baseline (ESN Q-learning, SARSA, actor-critic). This factory sits above
// train/, baselines/ and dist/, so none of them needs to know the others.
#pragma once

#include <functional>
#include <memory>
#include <string_view>

#include "spsarl/baselines/esn_task.hpp"
#include "spsarl/config/config.hpp"
#include "spsarl/train/algorithm.hpp"

namespace spsarl::dist {
class Communicator;
class MpiEvaluator;
}  // namespace spsarl::dist

namespace spsarl::run {

/// True for the methods make_baseline builds: "q", "sarsa", "actor_critic".
[[nodiscard]] bool is_baseline(std::string_view method) noexcept;

/// What a baseline is built from: the task (train::make_task_setup) and the config's seed,
/// evaluation protocol, [baseline] section and iterations.
[[nodiscard]] baselines::BaselineSpec baseline_spec(const config::Config& config);

/// The baseline algorithm of config.run.method, at iteration 0 (call restore() to resume).
/// Throws std::invalid_argument for any other method (including "spsa").
[[nodiscard]] std::unique_ptr<train::Algorithm> make_baseline(const config::Config& config);

/// Puts a decorator around the evaluator SPSA runs its episodes on (`mpi`: the same evaluator when
/// it spreads over ranks, else null), or returns null to leave it alone. The decorator holds
/// `inner` by reference; the bundle keeps both alive. RunSession passes the test-only fault
/// injection this way (src/run/fault_injection.hpp), so no production type knows about faults.
using WrapEvaluator =
    std::function<std::unique_ptr<train::Evaluator>(train::Evaluator& inner, dist::MpiEvaluator* mpi)>;

/// An algorithm with the evaluator it runs its episodes on (SPSA), kept alive together.
struct AlgorithmBundle {
  std::unique_ptr<train::Evaluator> evaluator;  ///< null for a baseline
  std::unique_ptr<train::Evaluator> wrapper;    ///< what WrapEvaluator put around `evaluator`, if anything
  dist::MpiEvaluator* mpi = nullptr;            ///< `evaluator` when it spreads over ranks
  std::unique_ptr<train::Algorithm> algorithm;
  ~AlgorithmBundle();
  AlgorithmBundle();
  AlgorithmBundle(AlgorithmBundle&&) noexcept;
  AlgorithmBundle& operator=(AlgorithmBundle&&) noexcept;
};

/// Builds the run's algorithm. SPSA under `comm` spreads its episodes over the ranks (the root
/// asks `stop_source` and forwards its answer with every iteration key); baselines learn from
/// one episode at a time and always run in this process. `wrap`, if given, decorates SPSA's evaluator.
[[nodiscard]] AlgorithmBundle make_algorithm(const config::Config& config, dist::Communicator* comm,
                                             std::function<bool()> stop_source, const WrapEvaluator& wrap = {});

}  // namespace spsarl::run
