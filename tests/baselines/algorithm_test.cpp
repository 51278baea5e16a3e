// The baselines as train::Algorithm: the factory, θ_0 shared with SPSA, determinism (same config
// and seed → bit-identical stats and θ) and resume (restore from state() mid-run → the same
// continuation as the uninterrupted run).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

#include "spsarl/baselines/episodic_loop.hpp"
#include "spsarl/baselines/esn_task.hpp"
#include "spsarl/env/registry.hpp"
#include "spsarl/policy/rollout.hpp"
#include "spsarl/run/make_algorithm.hpp"
#include "spsarl/train/episode_runner.hpp"
#include "spsarl/train/work_item.hpp"

namespace spsarl::baselines {
namespace {

// The baselines' EsnTask of config c, as run::make_baseline builds it.
baselines::EsnTask esn_task(const config::Config& c) {
  baselines::BaselineSpec spec = run::baseline_spec(c);
  return baselines::EsnTask(std::move(spec.task), spec.task_options);
}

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

// The same four cases without the readout bias (θ and the learners as before it existed).
class BaselineAlgorithmNoBias : public ::testing::TestWithParam<Case> {};

TEST_P(BaselineAlgorithmNoBias, DeterministicAndResumable) {
  const Case p = GetParam();
  config::Config c = make_config(p.method, p.env, p.head, 150);
  c.baseline.readout_bias = false;
  auto a = run::make_baseline(c), b = run::make_baseline(c);
  Recorder ra, rb;
  ra.algorithm = a.get();
  rb.algorithm = b.get();
  ASSERT_EQ(a->run(ra).status, train::RunStatus::kCompleted);
  (void)b->run(rb);
  for (std::size_t i = 0; i < ra.stats.size(); ++i) expect_same(ra.stats[i], rb.stats[i]);
  EXPECT_EQ(a->theta(), b->theta());
  EXPECT_NE(a->theta(), a->theta_initial());
}

INSTANTIATE_TEST_SUITE_P(Methods, BaselineAlgorithmNoBias,
                         ::testing::Values(Case{"q", "MountainCar-v0", "greedy"},
                                           Case{"actor_critic", "Acrobot-v1", "softmax"},
                                           Case{"actor_critic", "MountainCarContinuous-v0",
                                                "gaussian"}),
                         [](const auto& param_info) {
                           return std::string(param_info.param.method) + "_" +
                                  param_info.param.head;
                         });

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
  const train::Trainer spsa = train::make_trainer(c);  // the SPSA run of the same config
  EXPECT_EQ(q->theta_initial(), spsa.theta_initial());
  // The readout bias is on by default: θ = [W_s, W_h, W_q, b_q], the first three SPSA's θ_0.
  ASSERT_EQ(q->layout().size(), 4u);
  EXPECT_EQ(q->layout()[0].name, "W_s");
  EXPECT_EQ(q->layout()[2].name, "W_q");
  EXPECT_EQ(q->layout()[2].rows, 3);  // Acrobot: 3 actions
  EXPECT_EQ(q->layout()[3].name, "b_q");
  EXPECT_EQ(q->layout()[3].rows, 3);
  EXPECT_EQ(q->layout()[3].cols, 1);
  EXPECT_EQ(q->layout()[3].offset, q->layout()[2].offset + q->layout()[2].size());
  EXPECT_EQ(q->theta_initial().head(spsa.theta_initial().size()), spsa.theta_initial());
  EXPECT_EQ(q->theta_initial().tail(3).norm(), 0.0);  // the bias starts at zero

  config::Config no_bias = make_config("q", "Acrobot-v1", "greedy", 100);
  no_bias.baseline.readout_bias = false;  // θ is the SPSA runs' θ_0 exactly, as before the bias
  EXPECT_EQ(run::make_baseline(no_bias)->theta_initial(), spsa.theta_initial());
  EXPECT_EQ(run::make_baseline(no_bias)->layout().size(), 3u);

  auto names_of = [](const train::Algorithm& a) {
    std::vector<std::string> names;
    for (const auto& b : a.layout()) names.push_back(b.name);
    EXPECT_EQ(optim::layout_size(a.layout()), a.theta().size());
    return names;
  };
  auto ac = run::make_baseline(make_config("actor_critic", "MountainCarContinuous-v0", "gaussian", 100));
  EXPECT_EQ(names_of(*ac),
            (std::vector<std::string>{"W_s", "W_h", "W_mu", "b_mu", "W_sd", "b_sd", "W_v", "b_v"}));
  EXPECT_EQ(ac->state().size(), 5u);
  // The mean, sd and value readouts and their biases start at zero.
  EXPECT_EQ(ac->theta_initial().tail(3 * 41).norm(), 0.0);
  config::Config ac_plain =
      make_config("actor_critic", "MountainCarContinuous-v0", "gaussian", 100);
  ac_plain.baseline.readout_bias = false;
  EXPECT_EQ(names_of(*run::make_baseline(ac_plain)),
            (std::vector<std::string>{"W_s", "W_h", "W_mu", "W_sd", "W_v"}));
  config::Config softmax = make_config("actor_critic", "Acrobot-v1", "softmax", 100);
  auto sm = run::make_baseline(softmax);
  EXPECT_EQ(names_of(*sm),
            (std::vector<std::string>{"W_s", "W_h", "W_logits", "b_logits", "W_v", "b_v"}));
  // The softmax actor starts from θ_0's W_a (the SPSA runs' θ_0), its bias from zero.
  const optim::Block w_a = spsa.layout()[2];
  EXPECT_EQ(sm->theta_initial().segment(sm->layout()[2].offset, w_a.size()),
            spsa.theta_initial().segment(w_a.offset, w_a.size()));
  EXPECT_EQ(sm->theta_initial().segment(sm->layout()[3].offset, 3).norm(), 0.0);

  EXPECT_THROW((void)run::make_baseline(make_config("spsa", "Acrobot-v1", "greedy", 100)), std::invalid_argument);
  EXPECT_TRUE(run::is_baseline("sarsa"));
  EXPECT_FALSE(run::is_baseline("spsa"));

  train::StateVectors bad = q->state();
  bad.at("theta")[0] += 1.0;  // another reservoir
  EXPECT_THROW(q->restore(0, bad), std::invalid_argument);
}

TEST(ReadoutBias, FeaturesEndWithAConstantOne) {
  config::Config c = make_config("q", "Acrobot-v1", "greedy", 100);
  EsnTask with = esn_task(c);
  EXPECT_TRUE(with.bias());
  EXPECT_EQ(with.n_features(), with.reservoir_units() + 1);
  Eigen::VectorXd x = with.begin_episode(3);
  EXPECT_EQ(x.size(), 41);
  EXPECT_EQ(x[40], 1.0);
  x = with.advance();
  EXPECT_EQ(x[40], 1.0);
  c.baseline.readout_bias = false;
  EsnTask without = esn_task(c);
  EXPECT_EQ(without.n_features(), without.reservoir_units());
  const Eigen::VectorXd h = without.begin_episode(3);
  EXPECT_EQ(h.size(), 40);
  EXPECT_EQ(h, Eigen::VectorXd(with.begin_episode(3)).head(40));  // the same reservoir state
}

// The evaluation runs y = readout · x through the head: a zero W with a bias column picks a
// constant action (which no bias-free readout of a zero-mean reservoir can), and a bias-free W
// gives the policy SPSA's episode rollout gives on [W_s, W_h, W].
TEST(ReadoutBias, EvaluationUsesTheBias) {
  // Greedy (CartPole: pushing left and right always fall at different steps from this start).
  const config::Config c = make_config("q", "CartPole-v1", "greedy", 200);
  EsnTask task = esn_task(c);
  const train::WorkItem item{.iteration = 4, .direction = 0, .sign = train::Sign::kEvaluation, .episode = 0};
  const std::uint64_t env_seed = rng::derive_seed(train::episode_key(c.run.seed, item, true, rng::Purpose::kEnvReset));
  auto constant_episode = [&](const char* id, int max_steps, auto act) {
    std::unique_ptr<env::Env> e = env::make(id, {.max_episode_steps = max_steps});
    e->reset(env_seed);
    EsnTask::Evaluation ev;
    for (;;) {
      const env::StepResult r = act(*e);
      ev.mean_return += r.reward;
      ++ev.steps;
      if (r.done()) return ev;
    }
  };
  std::vector<std::int64_t> steps;
  for (int action = 0; action < 2; ++action) {
    Eigen::MatrixXd readout = Eigen::MatrixXd::Zero(2, 41);
    readout(action, 40) = 1.0;
    const EsnTask::Evaluation ev = task.evaluate(4, readout);
    const EsnTask::Evaluation want =
        constant_episode("CartPole-v1", 200, [&](env::Env& e) { return e.step(action); });
    EXPECT_EQ(ev.mean_return, want.mean_return) << "action " << action;
    EXPECT_EQ(ev.steps, want.steps);
    steps.push_back(ev.steps);
  }
  EXPECT_NE(steps[0], steps[1]);  // so the bias, not a default action, chose them

  // Gaussian: a bias of +1 on the mean and −50 on σ's input (σ ≈ 2e-22) is the constant action +1.
  const config::Config g = make_config("actor_critic", "MountainCarContinuous-v0", "gaussian", 300);
  EsnTask gtask = esn_task(g);
  Eigen::MatrixXd readout = Eigen::MatrixXd::Zero(2, 41);
  readout(0, 40) = 1.0;
  readout(1, 40) = -50.0;
  const std::array<double, 1> push{1.0};
  const EsnTask::Evaluation want = constant_episode("MountainCarContinuous-v0", 300, [&](env::Env& e) {
    return e.step(std::span<const double>(push));
  });
  EXPECT_EQ(gtask.evaluate(4, readout).mean_return, want.mean_return);
  readout(0, 40) = 0.0;  // without the mean's bias the sampled actions cost differently
  EXPECT_NE(gtask.evaluate(4, readout).mean_return, want.mean_return);

  // Without the bias: the policy SPSA's rollout gives on [W_s, W_h, W] (Acrobot, greedy).
  config::Config plain = make_config("q", "Acrobot-v1", "greedy", 200);
  plain.baseline.readout_bias = false;
  EsnTask no_bias = esn_task(plain);
  train::TaskSetup setup = train::make_task_setup(plain);
  Eigen::VectorXd theta = setup.theta_initial;
  const optim::Block w_a = setup.layout[2];
  theta.segment(w_a.offset, w_a.size()) *= 50.0;  // a readout far from greedy ties
  const Eigen::MatrixXd w =
      Eigen::Map<const Eigen::MatrixXd>(theta.data() + w_a.offset, w_a.rows, w_a.cols);
  policy::Policy policy(setup.policy, setup.head);
  for (std::int64_t k = 0; k < 3; ++k) {
    const train::WorkItem item_k{
        .iteration = k, .direction = 0, .sign = train::Sign::kEvaluation, .episode = 0};
    rng::Stream actions(train::episode_key(plain.run.seed, item_k, true, rng::Purpose::kAction));
    const policy::EpisodeResult r = policy::run_episode(
        *setup.env, *setup.filter, policy, {theta.data(), static_cast<std::size_t>(theta.size())},
        rng::derive_seed(train::episode_key(plain.run.seed, item_k, true, rng::Purpose::kEnvReset)),
        actions);
    const EsnTask::Evaluation ev = no_bias.evaluate(k, w);
    EXPECT_EQ(ev.mean_return, r.total_reward) << "k = " << k;
    EXPECT_EQ(ev.steps, r.steps);
  }
}

TEST(ReadoutDivergence, ProblemNamesTheNormAndTheLimit) {
  Eigen::MatrixXd w = Eigen::MatrixXd::Constant(2, 2, 3.0);  // Frobenius norm 6
  EXPECT_EQ(readout_problem("the Q readout", w, 6.0), "");
  EXPECT_EQ(readout_problem("the Q readout", w, 5.0),
            "the Q readout's norm 6 exceeds baseline.max_readout_norm = 5");
  w(1, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(readout_problem("the Q readout", w, 1e300), "the Q readout is not finite");
  w(1, 0) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(readout_problem("the actor readout", w, 1e300), "the actor readout is not finite");
}

// A readout that grows past baseline.max_readout_norm stops the run as diverged, at the first
// iteration whose training episode took it there, with θ of the iteration before.
TEST(ReadoutDivergence, ARunPastTheNormLimitIsDiverged) {
  for (const Case p :
       {Case{"q", "MountainCar-v0", "greedy"}, Case{"sarsa", "MountainCar-v0", "greedy"},
        Case{"actor_critic", "Acrobot-v1", "softmax"}}) {
    config::Config c = make_config(p.method, p.env, p.head, 150);
    auto free_run = run::make_baseline(c);
    Recorder all;
    all.algorithm = free_run.get();
    ASSERT_EQ(free_run->run(all).status, train::RunStatus::kCompleted) << p.method;
    // A limit just above θ after iteration 1: iteration 2 (or a later one) crosses it.
    const optim::BlockLayout& l = free_run->layout();
    auto readout_norm = [&](const Eigen::VectorXd& t) {
      return t.segment(l[2].offset, t.size() - l[2].offset).norm();
    };
    c.baseline.max_readout_norm = readout_norm(all.states[1].at("theta")) * (1.0 + 1e-12) + 1e-300;
    auto limited = run::make_baseline(c);
    Recorder r;
    r.algorithm = limited.get();
    const train::TrainResult res = limited->run(r);
    ASSERT_EQ(res.status, train::RunStatus::kDiverged) << p.method;
    EXPECT_NE(res.message.find("exceeds baseline.max_readout_norm"), std::string::npos)
        << res.message;
    ASSERT_GE(res.next_iteration, 2);
    EXPECT_EQ(static_cast<std::int64_t>(r.stats.size()), res.next_iteration + 1);
    EXPECT_TRUE(
        std::isnan(r.stats.back().eval_return));  // the diverged iteration has no evaluation
    EXPECT_EQ(limited->next_iteration(), res.next_iteration);
    EXPECT_EQ(limited->theta(),
              all.states[static_cast<std::size_t>(res.next_iteration - 1)].at("theta"));
    EXPECT_LE(readout_norm(limited->theta()), c.baseline.max_readout_norm);
  }
}

}  // namespace
}  // namespace spsarl::baselines
