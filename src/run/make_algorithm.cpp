// run.method → algorithm (+ evaluator), and the test-only NaN injector.
#include "spsarl/run/make_algorithm.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "spsarl/baselines/actor_critic_algorithm.hpp"
#include "spsarl/baselines/td_algorithm.hpp"
#include "spsarl/dist/mpi_evaluator.hpp"
#include "spsarl/train/evaluator.hpp"

namespace spsarl::run {
namespace {

// The first θ⁺ return of iteration `at` becomes NaN, so the divergence path can be tested end to
// end without a numerically broken config (train::FaultPlan::nan_at).
class NanInjector final : public train::Evaluator {
 public:
  NanInjector(train::Evaluator& inner, std::int64_t at) : inner_(inner), at_(at) {}
  void evaluate(const optim::Spsa& spsa, const optim::Ask& ask, std::span<const train::WorkItem> items,
                const Eigen::VectorXd& theta, std::span<train::EpisodeOutcome> out) override {
    inner_.evaluate(spsa, ask, items, theta, out);
    for (std::size_t i = 0; i < items.size(); ++i)
      if (items[i].iteration == at_ && items[i].sign == train::Sign::kPlus) {
        out[i].total_reward = std::nan("");
        break;
      }
  }

 private:
  train::Evaluator& inner_;
  std::int64_t at_;
};

}  // namespace

AlgorithmBundle::AlgorithmBundle() = default;
AlgorithmBundle::~AlgorithmBundle() = default;
AlgorithmBundle::AlgorithmBundle(AlgorithmBundle&&) noexcept = default;
AlgorithmBundle& AlgorithmBundle::operator=(AlgorithmBundle&&) noexcept = default;

bool is_baseline(std::string_view method) noexcept {
  return method == "q" || method == "sarsa" || method == "actor_critic";
}

std::unique_ptr<train::Algorithm> make_baseline(const config::Config& config) {
  switch (config.run.method) {
    case config::Method::kQ:
    case config::Method::kSarsa: return std::make_unique<baselines::TdAlgorithm>(config);
    case config::Method::kActorCritic: return std::make_unique<baselines::ActorCriticAlgorithm>(config);
    case config::Method::kSpsa: break;
  }
  throw std::invalid_argument("make_baseline: run.method 'spsa' is not a baseline (q, sarsa, actor_critic)");
}

AlgorithmBundle make_algorithm(const config::Config& config, dist::Communicator* comm,
                               std::function<bool()> stop_source, const train::FaultPlan& faults) {
  AlgorithmBundle b;
  if (config::is_baseline(config.run.method)) {
    b.algorithm = make_baseline(config);
    return b;
  }
  if (comm != nullptr) {
    auto m = std::make_unique<dist::MpiEvaluator>(config, *comm, std::move(stop_source), faults);
    b.mpi = m.get();
    b.evaluator = std::move(m);
  } else {
    b.evaluator = std::make_unique<train::SerialEvaluator>(config);
  }
  train::Evaluator* evaluator = b.evaluator.get();
  if (faults.nan_at) {
    b.injector = std::make_unique<NanInjector>(*b.evaluator, *faults.nan_at);
    evaluator = b.injector.get();
  }
  b.algorithm = std::make_unique<train::SpsaAlgorithm>(config, *evaluator);
  return b;
}

}  // namespace spsarl::run
