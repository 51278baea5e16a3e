// run.method → algorithm (+ evaluator, and whatever decorates it).
#include "spsarl/run/make_algorithm.hpp"

#include <optional>
#include <stdexcept>
#include <string>

#include "spsarl/baselines/actor_critic_algorithm.hpp"
#include "spsarl/baselines/td_algorithm.hpp"
#include "spsarl/dist/mpi_evaluator.hpp"
#include "spsarl/train/evaluator.hpp"
#include "spsarl/train/task_setup.hpp"

namespace spsarl::run {

AlgorithmBundle::AlgorithmBundle() = default;
AlgorithmBundle::~AlgorithmBundle() = default;
AlgorithmBundle::AlgorithmBundle(AlgorithmBundle&&) noexcept = default;
AlgorithmBundle& AlgorithmBundle::operator=(AlgorithmBundle&&) noexcept = default;

bool is_baseline(std::string_view method) noexcept {
  const std::optional<config::Method> m = core::find_enum<config::Method>(method);
  return m && config::is_baseline(*m);
}

baselines::BaselineSpec baseline_spec(const config::Config& config) {
  return baselines::BaselineSpec{
      .task = train::make_task_setup(config),
      .task_options = {.run_seed = config.run.seed,
                       .common_random_numbers = config.spsa.common_random_numbers,
                       .readout_bias = config.baseline.readout_bias,
                       .evaluation_episodes = config.spsa.evaluation_episodes},
      .baseline = config.baseline,
      .iterations = config.run.iterations,
  };
}

std::unique_ptr<train::Algorithm> make_baseline(const config::Config& config) {
  switch (config.run.method) {
    case config::Method::kQ:
      return std::make_unique<baselines::TdAlgorithm>(baselines::TdRule::kQLearning, baseline_spec(config));
    case config::Method::kSarsa:
      return std::make_unique<baselines::TdAlgorithm>(baselines::TdRule::kSarsa, baseline_spec(config));
    case config::Method::kActorCritic: return std::make_unique<baselines::ActorCriticAlgorithm>(baseline_spec(config));
    case config::Method::kSpsa: break;
  }
  throw std::invalid_argument("make_baseline: run.method 'spsa' is not a baseline (q, sarsa, actor_critic)");
}

AlgorithmBundle make_algorithm(const config::Config& config, dist::Communicator* comm,
                               std::function<bool()> stop_source, const WrapEvaluator& wrap) {
  AlgorithmBundle b;
  if (config::is_baseline(config.run.method)) {
    b.algorithm = make_baseline(config);
    return b;
  }
  // The task is built once per process: θ_0 (its eigenvalue solve included) for the trainer,
  // the sized policy for the runner, which builds only its own environment and buffers.
  train::TaskSetup task = train::make_task_setup(config);
  const train::RunnerSpec runner = train::runner_spec(config, task);
  if (comm != nullptr) {
    auto m = std::make_unique<dist::MpiEvaluator>(runner, dist::mpi_options(config), *comm, std::move(stop_source));
    b.mpi = m.get();
    b.evaluator = std::move(m);
  } else {
    b.evaluator = std::make_unique<train::SerialEvaluator>(runner);
  }
  train::Evaluator* evaluator = b.evaluator.get();
  if (wrap) b.wrapper = wrap(*b.evaluator, b.mpi);
  if (b.wrapper) evaluator = b.wrapper.get();
  b.algorithm = std::make_unique<train::SpsaAlgorithm>(train::make_trainer(config, std::move(task)), *evaluator);
  return b;
}

}  // namespace spsarl::run
