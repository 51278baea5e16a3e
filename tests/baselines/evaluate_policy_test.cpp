// `spsarl evaluate` acts on a baseline's θ exactly as the baseline's own evaluation did: mapped by
// baselines::acting_policy and rolled out as train::PolicyEvaluator rolls out (policy::run_episode
// with the readout), on the keys of the training's evaluation episodes, every logged θ gives the
// logged eval_return and eval_steps bit for bit, with and without the readout bias.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "spsarl/baselines/policy_theta.hpp"
#include "spsarl/policy/rollout.hpp"
#include "spsarl/run/make_algorithm.hpp"
#include "spsarl/train/task_setup.hpp"
#include "spsarl/train/work_item.hpp"

namespace spsarl::baselines {
namespace {

struct Logged final : train::TrainerObserver {
  std::vector<train::IterationStats> stats;
  std::vector<Eigen::VectorXd> thetas;
  void on_iteration(const train::IterationStats& s, std::int64_t,
                    const Eigen::VectorXd& theta) override {
    stats.push_back(s);
    thetas.push_back(theta);
  }
  bool should_stop() override { return false; }
};

struct Case {
  const char* method;
  const char* env;
  const char* head;
  bool bias;
};

class EvaluateBaselinePolicy : public ::testing::TestWithParam<Case> {};

TEST_P(EvaluateBaselinePolicy, ReproducesTheLoggedEvaluation) {
  const Case p = GetParam();
  config::Config c = config::parse_config(
      "[run]\nname = \"t\"\niterations = 5\nseed = 7\nmethod = \"" + std::string(p.method) +
          "\"\n[env]\nid = \"" + p.env + "\"\nmax_episode_steps = 150\n[policy]\nhead = \"" +
          p.head +
          "\"\n[spsa]\nevaluation_episodes = 2\n[baseline]\nepsilon_decay_iterations = 3\n",
      "test.toml");
  c.baseline.readout_bias = p.bias;
  auto algorithm = run::make_baseline(c);
  Logged logged;
  ASSERT_EQ(algorithm->run(logged).status, train::RunStatus::kCompleted);
  ASSERT_EQ(logged.stats.size(), 5u);
  EXPECT_EQ(algorithm->layout().back().name.substr(0, 2), p.bias ? "b_" : "W_");

  train::TaskSetup setup = train::make_task_setup(c);
  policy::Policy policy(setup.policy, setup.head);
  for (std::size_t i = 0; i < logged.stats.size(); ++i) {
    ActingPolicy acting = acting_policy(algorithm->layout(), logged.thetas[i], setup.layout);
    ASSERT_TRUE(acting.readout.has_value());
    EXPECT_EQ(acting.readout->bias(), p.bias);
    const std::int64_t k = logged.stats[i].iteration;
    double mean = 0.0;
    std::int64_t steps = 0;
    for (int e = 0; e < c.spsa.evaluation_episodes; ++e) {
      const train::WorkItem item{
          .iteration = k, .direction = 0, .sign = train::Sign::kEvaluation, .episode = e};
      const bool crn = c.spsa.common_random_numbers;
      rng::Stream actions(train::episode_key(c.run.seed, item, crn, rng::Purpose::kAction));
      const std::uint64_t env_seed =
          rng::derive_seed(train::episode_key(c.run.seed, item, crn, rng::Purpose::kEnvReset));
      const policy::EpisodeResult r = policy::run_episode(
          *setup.env, *setup.filter, policy,
          {acting.esn_theta.data(), static_cast<std::size_t>(acting.esn_theta.size())}, env_seed,
          actions, policy::RolloutOptions{.readout = &*acting.readout});
      mean += r.total_reward;
      steps += r.steps;
    }
    mean /= c.spsa.evaluation_episodes;
    const double want = logged.stats[i].eval_return;
    EXPECT_EQ(std::memcmp(&mean, &want, sizeof mean), 0)
        << "k = " << k << ": " << mean << " vs " << want;
    EXPECT_EQ(steps, logged.stats[i].eval_steps) << "k = " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Methods, EvaluateBaselinePolicy,
    ::testing::Values(Case{"q", "CartPole-v1", "greedy", true},
                      Case{"q", "CartPole-v1", "greedy", false},
                      Case{"sarsa", "Acrobot-v1", "greedy", true},
                      Case{"sarsa", "Acrobot-v1", "greedy", false},
                      Case{"actor_critic", "CartPole-v1", "softmax", true},
                      Case{"actor_critic", "CartPole-v1", "softmax", false},
                      Case{"actor_critic", "MountainCarContinuous-v0", "gaussian", true},
                      Case{"actor_critic", "MountainCarContinuous-v0", "gaussian", false}));

}  // namespace
}  // namespace spsarl::baselines
