// The baselines as train::Algorithm: the factory, θ_0 shared with SPSA, determinism (same config
// and seed → bit-identical stats and θ) and resume (restore from state() mid-run → the same
// continuation as the uninterrupted run).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "spsarl/train/episode_runner.hpp"
#include "spsarl/run/make_algorithm.hpp"

namespace spsarl::baselines {
namespace {

struct Recorder final : train::TrainerObserver {
  std::vector<train::IterationStats> stats;
  std::vector<train::StateVectors> states;
  const train::Algorithm* algorithm = nullptr;
  std::int64_t stop_after = -1;
  void on_iteration(const train::IterationStats& s, std::int64_t next, const Eigen::VectorXd&) override {
    stats.push_back(s);
    states.push_back(algorithm->state());
    EXPECT_EQ(next, algorithm->next_iteration());
  }
  bool should_stop() override { return stop_after >= 0 && static_cast<std::int64_t>(stats.size()) >= stop_after; }
};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same(const train::IterationStats& a, const train::IterationStats& b) {
  EXPECT_EQ(a.iteration, b.iteration);
  EXPECT_TRUE(same_bits(a.f_plus, b.f_plus)) << a.f_plus << " vs " << b.f_plus;
  EXPECT_TRUE(same_bits(a.eval_return, b.eval_return));
  EXPECT_TRUE(same_bits(a.gradient_norm, b.gradient_norm));
  EXPECT_EQ(a.eval_steps, b.eval_steps);
  EXPECT_EQ(a.episode_steps, b.episode_steps);
}

config::Config make_config(const std::string& method, const std::string& env, const std::string& head, int limit) {
  return config::parse_config("[run]\nname = \"t\"\niterations = 6\nseed = 11\nmethod = \"" + method +
                                  "\"\n[env]\nid = \"" + env + "\"\nmax_episode_steps = " + std::to_string(limit) +
                                  "\n[policy]\nhead = \"" + head + "\"\n[baseline]\nepsilon_decay_iterations = 4\n",
                              "test.toml");
}

struct Case {
  const char* method;
  const char* env;
  const char* head;
};

class BaselineAlgorithm : public ::testing::TestWithParam<Case> {};

TEST_P(BaselineAlgorithm, DeterministicAndResumable) {
  const Case p = GetParam();
  const config::Config c = make_config(p.method, p.env, p.head, 150);
  auto a = run::make_baseline(c);
  Recorder ra;
  ra.algorithm = a.get();
  ASSERT_EQ(a->run(ra).status, train::RunStatus::kCompleted);
  ASSERT_EQ(ra.stats.size(), 6u);
  EXPECT_EQ(a->next_iteration(), 6);
  EXPECT_EQ(a->theta().size(), optim::layout_size(a->layout()));
  EXPECT_NE(a->theta(), a->theta_initial());  // it learnt something
  for (const auto& s : ra.stats) {
    EXPECT_TRUE(std::isnan(s.f_minus));
    EXPECT_EQ(s.c_k, 0.0);
    EXPECT_EQ(s.active_block, -1);
    EXPECT_GT(s.eval_steps, 0);
    EXPECT_TRUE(std::isfinite(s.eval_return));
  }

  // Same config and seed: bit-identical.
  auto b = run::make_baseline(c);
  Recorder rb;
  rb.algorithm = b.get();
  (void)b->run(rb);
  for (std::size_t i = 0; i < ra.stats.size(); ++i) expect_same(ra.stats[i], rb.stats[i]);
  EXPECT_EQ(a->theta(), b->theta());

  // Stop after 3 iterations, resume a fresh instance from the saved state.
  auto first = run::make_baseline(c);
  Recorder r1;
  r1.algorithm = first.get();
  r1.stop_after = 3;
  EXPECT_EQ(first->run(r1).status, train::RunStatus::kStopped);
  auto second = run::make_baseline(c);
  second->restore(first->next_iteration(), first->state());
  Recorder r2;
  r2.algorithm = second.get();
  ASSERT_EQ(second->run(r2).status, train::RunStatus::kCompleted);
  ASSERT_EQ(r2.stats.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) expect_same(ra.stats[3 + i], r2.stats[i]);
  EXPECT_EQ(a->theta(), second->theta());
  for (const auto& [name, v] : a->state()) EXPECT_EQ(v, second->state().at(name)) << name;
}

INSTANTIATE_TEST_SUITE_P(Methods, BaselineAlgorithm,
                         ::testing::Values(Case{"q", "MountainCar-v0", "greedy"},
                                           Case{"sarsa", "Acrobot-v1", "greedy"},
                                           Case{"actor_critic", "Acrobot-v1", "softmax"},
                                           Case{"actor_critic", "MountainCarContinuous-v0", "gaussian"}),
                         [](const auto& param_info) {
                           return std::string(param_info.param.method) + "_" + param_info.param.head;
                         });

TEST(BaselineFactory, SharesTheSpsaInitialisationAndNamesBlocks) {
  const config::Config c = make_config("q", "Acrobot-v1", "greedy", 100);
  auto q = run::make_baseline(c);
  train::Trainer spsa(c);  // the SPSA run of the same config
  EXPECT_EQ(q->theta_initial(), spsa.theta_initial());
  ASSERT_EQ(q->layout().size(), 3u);
  EXPECT_EQ(q->layout()[0].name, "W_s");
  EXPECT_EQ(q->layout()[2].name, "W_q");
  EXPECT_EQ(q->layout()[2].rows, 3);  // Acrobot: 3 actions

  auto ac = run::make_baseline(make_config("actor_critic", "MountainCarContinuous-v0", "gaussian", 100));
  std::vector<std::string> names;
  for (const auto& b : ac->layout()) names.push_back(b.name);
  EXPECT_EQ(names, (std::vector<std::string>{"W_s", "W_h", "W_mu", "W_sd", "W_v"}));
  EXPECT_EQ(ac->state().size(), 5u);
  EXPECT_EQ(ac->theta_initial().tail(3 * 40).norm(), 0.0);  // mean, sd and value readouts start at zero

  EXPECT_THROW((void)run::make_baseline(make_config("spsa", "Acrobot-v1", "greedy", 100)), std::invalid_argument);
  EXPECT_TRUE(run::is_baseline("sarsa"));
  EXPECT_FALSE(run::is_baseline("spsa"));

  train::StateVectors bad = q->state();
  bad.at("theta")[0] += 1.0;  // another reservoir
  EXPECT_THROW(q->restore(0, bad), std::invalid_argument);
}

}  // namespace
}  // namespace spsarl::baselines
