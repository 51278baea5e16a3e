// `spsarl evaluate`'s pieces: the statistics (IQM rule), the evaluation keys, and episodes of a
// fixed policy (deterministic, keyed by episode index alone, modes, recorded trajectories).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <vector>

#include "spsarl/config/config.hpp"
#include "spsarl/core/return_stats.hpp"
#include "spsarl/train/episode_runner.hpp"
#include "spsarl/train/policy_evaluator.hpp"

namespace spsarl::train {
namespace {

TEST(InterquartileMean, CutsAQuarterRoundedDownFromEachEnd) {
  // K = 8: the middle 4 of 1..8 are 3, 4, 5, 6.
  EXPECT_DOUBLE_EQ(interquartile_mean(std::vector<double>{8, 1, 7, 2, 6, 3, 5, 4}), 4.5);
  // K = 5: floor(5/4) = 1 cut from each end, the middle 3 averaged (scipy.stats.trim_mean(x,
  // 0.25)).
  EXPECT_DOUBLE_EQ(interquartile_mean(std::vector<double>{100, 1, 2, 3, -100}), 2.0);
  // K = 7: 1 cut from each end: mean of 2..6.
  EXPECT_DOUBLE_EQ(interquartile_mean(std::vector<double>{1, 2, 3, 4, 5, 6, 70}), 4.0);
  // K = 1..3: nothing cut.
  EXPECT_DOUBLE_EQ(interquartile_mean(std::vector<double>{5}), 5.0);
  EXPECT_DOUBLE_EQ(interquartile_mean(std::vector<double>{1, 2, 9}), 4.0);
  // An outlier on each side of K = 4 is ignored.
  EXPECT_DOUBLE_EQ(interquartile_mean(std::vector<double>{-1e9, 2, 4, 1e9}), 3.0);
}

TEST(InterquartileMean, NanOrEmptyIsNan) {
  EXPECT_TRUE(std::isnan(interquartile_mean(std::vector<double>{})));
  EXPECT_TRUE(std::isnan(interquartile_mean(std::vector<double>{1, std::nan(""), 3, 4})));
}

TEST(SummarizeReturns, MeanSampleSdExtremesAndLengths) {
  const std::vector<double> r{-100, -90, -110, -100};
  const std::vector<std::int64_t> len{100, 90, 110, 100};
  const ReturnStats s = summarize_returns(r, len);
  EXPECT_EQ(s.episodes, 4);
  EXPECT_EQ(s.steps, 400);
  EXPECT_DOUBLE_EQ(s.mean, -100.0);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(200.0 / 3.0));  // K − 1 in the denominator
  EXPECT_DOUBLE_EQ(s.min, -110.0);
  EXPECT_DOUBLE_EQ(s.max, -90.0);
  EXPECT_DOUBLE_EQ(s.iqm, -100.0);
  EXPECT_DOUBLE_EQ(s.mean_length, 100.0);
  EXPECT_DOUBLE_EQ(summarize_returns(std::vector<double>{3}, std::vector<std::int64_t>{7}).std,
                   0.0);
  EXPECT_THROW((void)summarize_returns(std::vector<double>{}, std::vector<std::int64_t>{}),
               std::invalid_argument);
}

TEST(SummarizeReturns, ADivergedEpisodeMakesEveryReturnStatisticNan) {
  const ReturnStats s = summarize_returns(std::vector<double>{1, std::nan(""), 3},
                                          std::vector<std::int64_t>{1, 2, 3});
  EXPECT_TRUE(std::isnan(s.mean) && std::isnan(s.std) && std::isnan(s.min) && std::isnan(s.max) &&
              std::isnan(s.iqm));
  EXPECT_EQ(s.steps, 6);
}

TEST(EvaluationKey, DisjointFromEveryTrainingKeyAndPerEpisode) {
  std::set<std::uint64_t> training, evaluation;
  // Training reset seeds of run seed 7 (every sign, a few iterations/directions/episodes) and
  // evaluation seeds of S = 7: the same numbers would mean a training episode replayed.
  for (std::int64_t k = 0; k < 20; ++k)
    for (int j = 0; j < 3; ++j)
      for (Sign s : {Sign::kPlus, Sign::kMinus, Sign::kEvaluation})
        for (int e = 0; e < 3; ++e)
          training.insert(rng::derive_seed(
              episode_key(7, {.iteration = k, .direction = j, .sign = s, .episode = e}, false,
                          rng::Purpose::kEnvReset)));
  for (std::int64_t i = 0; i < 200; ++i) {
    evaluation.insert(rng::derive_seed(evaluation_key(7, i, rng::Purpose::kEvalEnvReset)));
    EXPECT_NE(rng::derive_seed(evaluation_key(7, i, rng::Purpose::kEvalEnvReset)),
              rng::derive_seed(evaluation_key(7, i, rng::Purpose::kEvalAction)));
  }
  EXPECT_EQ(evaluation.size(), 200u);  // one seed per episode
  for (const std::uint64_t s : evaluation) EXPECT_FALSE(training.contains(s));
  EXPECT_NE(rng::derive_seed(evaluation_key(7, 0, rng::Purpose::kEvalEnvReset)),
            rng::derive_seed(evaluation_key(8, 0, rng::Purpose::kEvalEnvReset)));
}

config::Config cartpole(const char* head) {
  return config::parse_config(R"(
[run]
seed = 3
[env]
id = "CartPole-v1"
max_episode_steps = 200
[policy]
reservoir_size = 12
output_scaling = 3.0
)",
                              "<test>", {std::string("policy.head=") + head});
}

TEST(PolicyEvaluator, EpisodeIDependsOnlyOnSAndI) {
  const config::Config c = cartpole("softmax");
  const Eigen::VectorXd theta = make_task_setup(c).theta_initial;
  PolicyEvaluator a(make_task_setup(c), theta, policy::ActionMode::kSample, 11),
      b(make_task_setup(c), theta, policy::ActionMode::kSample, 11);
  std::vector<EpisodeOutcome> forward;
  for (int i = 0; i < 6; ++i) forward.push_back(a.run(i));
  for (int i = 5; i >= 0; --i) {  // another evaluator, the other order: the same episodes
    const EpisodeOutcome o = b.run(i);
    EXPECT_EQ(o.total_reward, forward[static_cast<std::size_t>(i)].total_reward);
    EXPECT_EQ(o.steps, forward[static_cast<std::size_t>(i)].steps);
  }
  PolicyEvaluator other_seed(make_task_setup(c), theta, policy::ActionMode::kSample, 12);
  int differ = 0;
  for (int i = 0; i < 6; ++i)
    differ += other_seed.run(i).steps != forward[static_cast<std::size_t>(i)].steps;
  EXPECT_GT(differ, 0);
}

TEST(PolicyEvaluator, MeanModeOfSoftmaxIsTheGreedyPolicy) {
  const config::Config soft = cartpole("softmax"), greedy = cartpole("greedy");
  const Eigen::VectorXd theta = make_task_setup(soft).theta_initial;
  PolicyEvaluator mean(make_task_setup(soft), theta, policy::ActionMode::kMean, 1),
      argmax(make_task_setup(greedy), theta, policy::ActionMode::kSample, 1);
  PolicyEvaluator sample(make_task_setup(soft), theta, policy::ActionMode::kSample, 1);
  int differ = 0;
  for (int i = 0; i < 8; ++i) {
    const EpisodeOutcome m = mean.run(i), g = argmax.run(i);
    EXPECT_EQ(m.total_reward, g.total_reward);
    EXPECT_EQ(m.steps, g.steps);
    differ += sample.run(i).steps != m.steps;
  }
  EXPECT_GT(differ, 0);  // sampling is not the argmax
}

TEST(PolicyEvaluator, RecordsOneRowPerStep) {
  const config::Config c = cartpole("greedy");
  PolicyEvaluator ev(make_task_setup(c), make_task_setup(c).theta_initial, policy::ActionMode::kSample, 4);
  policy::Trajectory t;
  const EpisodeOutcome o = ev.run(2, &t);
  ASSERT_EQ(static_cast<std::int64_t>(t.rows()), o.steps);
  EXPECT_EQ(t.observation_dim, 4);
  EXPECT_EQ(t.agent_dim, ev.setup().filter->output_dim());  // what the ESN saw
  EXPECT_EQ(t.state_dim, 4);
  EXPECT_EQ(t.action_dim, 1);
  EXPECT_EQ(t.observations.size(), t.rows() * 4);
  double sum = 0.0;
  for (const double r : t.rewards) sum += r;
  EXPECT_EQ(sum, o.total_reward);
  for (const double a : t.actions) EXPECT_TRUE(a == 0.0 || a == 1.0);
  const EpisodeOutcome plain = ev.run(2);  // recording changes nothing
  EXPECT_EQ(plain.total_reward, o.total_reward);
  EXPECT_EQ(plain.steps, o.steps);
}

TEST(PolicyEvaluator, RefusesAThetaOfAnotherShape) {
  const config::Config c = cartpole("greedy");
  EXPECT_THROW(PolicyEvaluator(make_task_setup(c), Eigen::VectorXd::Zero(5), policy::ActionMode::kSample, 0),
               std::invalid_argument);
}

}  // namespace
}  // namespace spsarl::train
