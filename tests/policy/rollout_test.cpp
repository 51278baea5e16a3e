// Tests of the rollout: reproducibility, no allocation per step, the time limit, divergence as
// NaN, mismatch errors; on the fake environment and on the registered classic-control ones.
#include "spsarl/policy/rollout.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <vector>

#include "../env/wide_env.hpp"
#include "../support/counting_new.hpp"
#include "fake_env.hpp"
#include "spsarl/env/registry.hpp"
#include "spsarl/optim/spsa.hpp"

namespace spsarl::policy {
namespace {

using testing::FakeEnv;

std::span<const double> as_span(const Eigen::VectorXd& v) {
  return {v.data(), static_cast<std::size_t>(v.size())};
}

rng::Stream action_stream(std::uint64_t episode) {
  return rng::Stream(rng::Key{.run_seed = 1, .purpose = rng::Purpose::kAction, .episode = episode});
}

struct Rig {
  std::unique_ptr<env::Env> env;
  env::ObservationFilter filter;
  Policy policy;
  Eigen::VectorXd theta;
  Rig(std::unique_ptr<env::Env> e, HeadKind head, std::uint64_t seed, double output_scaling = 1.0)
      : env(std::move(e)),
        filter(*env, env::ObservationMode::kPositions),
        policy(esn_config_for(*env, filter, head, EsnConfig{.output_scaling = output_scaling}), head),
        theta(policy_initial_theta(policy.config(), seed)) {}
};

TEST(Rollout, SameSeedsSameResult) {
  for (const HeadKind head :
       {HeadKind::kGreedy, HeadKind::kSoftmax, HeadKind::kGaussian, HeadKind::kDeterministic}) {
    const auto type =
        is_continuous(head) ? env::ActionType::kContinuous : env::ActionType::kDiscrete;
    Rig a(std::make_unique<FakeEnv>(type), head, 3), b(std::make_unique<FakeEnv>(type), head, 3);
    rng::Stream sa = action_stream(0), sb = action_stream(0);
    const EpisodeResult ra = run_episode(*a.env, a.filter, a.policy, as_span(a.theta), 17, sa);
    const EpisodeResult rb = run_episode(*b.env, b.filter, b.policy, as_span(b.theta), 17, sb);
    EXPECT_EQ(ra.total_reward, rb.total_reward);
    EXPECT_EQ(ra.steps, rb.steps);
    EXPECT_EQ(ra.terminated, rb.terminated);
    EXPECT_EQ(ra.truncated, rb.truncated);
    EXPECT_GT(ra.steps, 0);
    // Re-running the same policy object gives the same result again (the state is reset).
    rng::Stream sc = action_stream(0);
    const EpisodeResult rc = run_episode(*a.env, a.filter, a.policy, as_span(a.theta), 17, sc);
    EXPECT_EQ(ra.total_reward, rc.total_reward);
    EXPECT_EQ(ra.steps, rc.steps);
  }
}

TEST(Rollout, StepsWithinLimit) {
  Rig s(std::make_unique<FakeEnv>(env::ActionType::kDiscrete, 37), HeadKind::kSoftmax, 4, 1e-5);
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    rng::Stream st = action_stream(seed);
    const EpisodeResult r = run_episode(*s.env, s.filter, s.policy, as_span(s.theta), seed, st);
    EXPECT_LE(r.steps, 37);
    EXPECT_TRUE(r.terminated || r.truncated);
    if (r.truncated) {
      EXPECT_EQ(r.steps, 37);
    }
  }
}

TEST(Rollout, AllocationCounterCounts) {
  const long before = spsarl::testing::allocation_count();
  const Esn esn(EsnConfig{.n_inputs = 2, .n_outputs = 3});  // allocates its matrices
  EXPECT_GT(spsarl::testing::allocation_count() - before, 0);
  EXPECT_EQ(esn.theta_size(), 40 * 2 + 40 * 40 + 3 * 40);
}

TEST(Rollout, NoAllocationPerStep) {
  for (const HeadKind head :
       {HeadKind::kGreedy, HeadKind::kSoftmax, HeadKind::kGaussian, HeadKind::kDeterministic}) {
    const auto type =
        is_continuous(head) ? env::ActionType::kContinuous : env::ActionType::kDiscrete;
    Rig s(std::make_unique<FakeEnv>(type, 500), head, 5, 1e-3);
    rng::Stream st = action_stream(0);
    (void)run_episode(*s.env, s.filter, s.policy, as_span(s.theta), 1, st);  // warm up
    const long before = spsarl::testing::allocation_count();
    const EpisodeResult r = run_episode(*s.env, s.filter, s.policy, as_span(s.theta), 2, st);
    const long after = spsarl::testing::allocation_count();
    EXPECT_GT(r.steps, 10);
    EXPECT_EQ(after - before, 0) << "head " << to_string(head) << ", " << r.steps << " steps";
  }
}

// A user environment wider than any built-in (30 observation values, 3 continuous action
// dimensions): the buffers are sized from the environment, and a step still allocates nothing.
TEST(Rollout, WideUserEnvironmentAllocatesNothingPerStep) {
  for (const HeadKind head : {HeadKind::kGreedy, HeadKind::kSoftmax, HeadKind::kGaussian}) {
    const bool continuous = head == HeadKind::kGaussian;
    const env::EnvSpec spec = env::testing::WideEnv::spec(continuous);
    Rig s(std::make_unique<env::testing::WideEnv>(spec, env::Options{}), head, 5, 0.5);
    Rig t(std::make_unique<env::testing::WideEnv>(spec, env::Options{}), head, 5, 0.5);
    EXPECT_EQ(s.policy.config().n_inputs, 29);
    EXPECT_EQ(s.policy.config().n_outputs, continuous ? 6 : 3);
    rng::Stream st = action_stream(0), tt = action_stream(0);
    (void)run_episode(*s.env, s.filter, s.policy, as_span(s.theta), 1, st);  // warm up
    const long before = spsarl::testing::allocation_count();
    const EpisodeResult r = run_episode(*s.env, s.filter, s.policy, as_span(s.theta), 2, st);
    EXPECT_EQ(spsarl::testing::allocation_count() - before, 0) << "head " << to_string(head) << ", " << r.steps << " steps";
    EXPECT_GT(r.steps, 5);
    (void)run_episode(*t.env, t.filter, t.policy, as_span(t.theta), 1, tt);
    const EpisodeResult again = run_episode(*t.env, t.filter, t.policy, as_span(t.theta), 2, tt);
    EXPECT_EQ(r.total_reward, again.total_reward);
    EXPECT_EQ(r.steps, again.steps);
  }
}

// The baselines' double readout (RolloutOptions::readout): the head acts on W [h; 1], with no
// allocation per episode, and the readout's shape is checked against the ESN.
TEST(Rollout, LinearReadoutActsOnTheStateAndAllocatesNothing) {
  for (const HeadKind head :
       {HeadKind::kGreedy, HeadKind::kSoftmax, HeadKind::kGaussian, HeadKind::kDeterministic}) {
    const auto type =
        is_continuous(head) ? env::ActionType::kContinuous : env::ActionType::kDiscrete;
    Rig s(std::make_unique<FakeEnv>(type, 500), head, 5, 1e-3);
    const int n_h = s.policy.config().esn.reservoir_size, n_out = s.policy.config().n_outputs;
    // The readout's state part is θ's W_a rounded to float, as the ESN stores it, and its bias 0:
    // the same y up to the float accumulation of the ESN's readout (~1e-7 relative).
    const optim::Block w_a = policy_layout(s.policy.config())[2];
    Eigen::MatrixXd w(n_out, n_h + 1);
    w.leftCols(n_h) = Eigen::Map<const Eigen::MatrixXd>(s.theta.data() + w_a.offset, n_out, n_h)
                          .cast<float>()
                          .cast<double>();
    w.col(n_h).setZero();
    LinearReadout readout(w, true);
    struct Ys final : StepRecorder {
      std::vector<double> actions;
      void on_action(std::span<const double>, std::span<const double>, std::span<const double>,
                     std::span<const double> a) override {
        actions.insert(actions.end(), a.begin(), a.end());
      }
      void on_reward(double) override {}
    } plain, linear;
    rng::Stream sa = action_stream(4), sb = action_stream(4), sc = action_stream(4);
    (void)run_episode(*s.env, s.filter, s.policy, as_span(s.theta), 3, sa, {.recorder = &plain});
    (void)run_episode(*s.env, s.filter, s.policy, as_span(s.theta), 3, sb,
                      {.recorder = &linear, .readout = &readout});
    ASSERT_EQ(plain.actions.size(), linear.actions.size()) << to_string(head);
    for (std::size_t i = 0; i < plain.actions.size(); ++i)
      EXPECT_NEAR(plain.actions[i], linear.actions[i], 1e-5) << to_string(head) << " step " << i;
    const long before = spsarl::testing::allocation_count();
    const EpisodeResult r =
        run_episode(*s.env, s.filter, s.policy, as_span(s.theta), 2, sc, {.readout = &readout});
    EXPECT_EQ(spsarl::testing::allocation_count() - before, 0) << to_string(head);
    EXPECT_GT(r.steps, 10);
    // A dominant bias decides every action: the first output (greedy and softmax: action 0).
    w.col(n_h).setConstant(-1e6);
    w(0, n_h) = 1e6;
    readout.set_weights(w);
    Ys biased;
    (void)run_episode(*s.env, s.filter, s.policy, as_span(s.theta), 3, sb,
                      {.recorder = &biased, .readout = &readout});
    if (!is_continuous(head)) {
      for (const double a : biased.actions) {
        EXPECT_EQ(a, 0.0) << to_string(head);
      }
    }
    EXPECT_NE(biased.actions, plain.actions) << to_string(head);
  }
  Rig s(std::make_unique<FakeEnv>(env::ActionType::kDiscrete), HeadKind::kGreedy, 5);
  LinearReadout wrong(
      Eigen::MatrixXd::Zero(s.policy.config().n_outputs, s.policy.config().esn.reservoir_size), true);
  rng::Stream st = action_stream(0);
  EXPECT_THROW(
      (void)run_episode(*s.env, s.filter, s.policy, as_span(s.theta), 1, st, {.readout = &wrong}),
      std::invalid_argument);
}

// run_loaded_episode acts on the θ the policy already holds (the baselines' fixed reservoir) on the
// policy's buffers: on a 30-value user environment it is run_episode's episode, allocation-free.
TEST(Rollout, LoadedEpisodeIsTheEpisodeOfTheHeldThetaAndAllocatesNothing) {
  for (const HeadKind head :
       {HeadKind::kGreedy, HeadKind::kSoftmax, HeadKind::kGaussian, HeadKind::kDeterministic}) {
    const env::EnvSpec spec = env::testing::WideEnv::spec(is_continuous(head));
    Rig s(std::make_unique<env::testing::WideEnv>(spec, env::Options{}), head, 5, 0.5);
    const int n_out = s.policy.config().n_outputs, n_x = s.policy.config().esn.reservoir_size + 1;
    Eigen::MatrixXd w(n_out, n_x);
    for (int i = 0; i < n_out; ++i)
      for (int j = 0; j < n_x; ++j) w(i, j) = 0.3 * std::sin(7.0 * i + j);
    LinearReadout readout(w, true);
    for (LinearReadout* r : {static_cast<LinearReadout*>(nullptr), &readout}) {
      rng::Stream sa = action_stream(2), sb = action_stream(2);
      const EpisodeResult want =
          run_episode(*s.env, s.filter, s.policy, as_span(s.theta), 9, sa, {.readout = r});
      const long before = spsarl::testing::allocation_count();
      const EpisodeResult got =
          run_loaded_episode(*s.env, s.filter, s.policy, 9, sb, {.readout = r});
      EXPECT_EQ(spsarl::testing::allocation_count() - before, 0) << to_string(head);
      EXPECT_EQ(got.total_reward, want.total_reward) << to_string(head);
      EXPECT_EQ(got.steps, want.steps) << to_string(head);
      EXPECT_GT(got.steps, 5) << to_string(head);
    }
  }
  // The loaded episode checks the environment and the readout as run_episode does.
  Rig s(std::make_unique<FakeEnv>(env::ActionType::kDiscrete), HeadKind::kGreedy, 5);
  FakeEnv continuous(env::ActionType::kContinuous);
  rng::Stream st = action_stream(0);
  EXPECT_THROW((void)run_loaded_episode(continuous, s.filter, s.policy, 1, st, {}),
               std::invalid_argument);
  LinearReadout wrong(
      Eigen::MatrixXd::Zero(s.policy.config().n_outputs + 1, s.policy.config().esn.reservoir_size),
      false);
  EXPECT_THROW((void)run_loaded_episode(*s.env, s.filter, s.policy, 1, st, {.readout = &wrong}),
               std::invalid_argument);
}

TEST(Rollout, DivergedThetaGivesNaN) {
  Rig s(std::make_unique<FakeEnv>(env::ActionType::kContinuous), HeadKind::kGaussian, 6);
  Eigen::VectorXd theta = s.theta;
  theta[theta.size() - 1] = std::numeric_limits<double>::quiet_NaN();
  rng::Stream st = action_stream(0);
  const EpisodeResult r = run_episode(*s.env, s.filter, s.policy, as_span(theta), 1, st);
  EXPECT_TRUE(std::isnan(r.total_reward));
}

TEST(Rollout, RejectsMismatch) {
  auto discrete = std::make_unique<FakeEnv>(env::ActionType::kDiscrete);
  const env::ObservationFilter full(*discrete, env::ObservationMode::kFull);
  const env::ObservationFilter positions(*discrete, env::ObservationMode::kPositions);
  Policy policy(esn_config_for(*discrete, positions, HeadKind::kGreedy), HeadKind::kGreedy);
  const Eigen::VectorXd theta = policy_initial_theta(policy.config(), 1);
  rng::Stream st = action_stream(0);
  EXPECT_THROW((void)run_episode(*discrete, full, policy, as_span(theta), 1, st), std::invalid_argument);
  FakeEnv continuous(env::ActionType::kContinuous);
  EXPECT_THROW((void)run_episode(continuous, positions, policy, as_span(theta), 1, st), std::invalid_argument);
  EXPECT_THROW((void)esn_config_for(continuous, positions, HeadKind::kSoftmax), std::invalid_argument);
  const Eigen::VectorXd short_theta = theta.head(10);
  EXPECT_THROW((void)run_episode(*discrete, positions, policy, as_span(short_theta), 1, st), std::invalid_argument);
}

// The deterministic head draws nothing: the action stream is left untouched and a different stream
// gives the same episode, while the Gaussian head's episode depends on it.
TEST(Rollout, DeterministicHeadIgnoresActionStream) {
  Rig d(env::make("Pendulum-v1"), HeadKind::kDeterministic, 9, 1.0);
  rng::Stream s1 = action_stream(1), s2 = action_stream(2);
  const EpisodeResult r1 = run_episode(*d.env, d.filter, d.policy, as_span(d.theta), 5, s1);
  const EpisodeResult r2 = run_episode(*d.env, d.filter, d.policy, as_span(d.theta), 5, s2);
  EXPECT_EQ(r1.total_reward, r2.total_reward);
  rng::Stream fresh = action_stream(1);
  EXPECT_EQ(s1.uniform(), fresh.uniform());  // nothing was drawn from s1
  Rig g(env::make("Pendulum-v1"), HeadKind::kGaussian, 9, 1.0);
  rng::Stream g1 = action_stream(1), g2 = action_stream(2);
  EXPECT_NE(run_episode(*g.env, g.filter, g.policy, as_span(g.theta), 5, g1).total_reward,
            run_episode(*g.env, g.filter, g.policy, as_span(g.theta), 5, g2).total_reward);
}

// The registered environments (paper setups): reproducible, within the limit, allocation free.
TEST(Rollout, ClassicControlEnvironments) {
  struct Case {
    const char* id;
    HeadKind head;
    int n_inputs;
  };
  for (const Case c :
       {Case{"Acrobot-v1", HeadKind::kGreedy, 4}, Case{"Acrobot-v1", HeadKind::kSoftmax, 4},
        Case{"MountainCar-v0", HeadKind::kGreedy, 1},
        Case{"MountainCarContinuous-v0", HeadKind::kGaussian, 1},
        Case{"MountainCarContinuous-v0", HeadKind::kDeterministic, 1},
        Case{"Pendulum-v1", HeadKind::kDeterministic, 2},
        Case{"CartPole-v1", HeadKind::kGreedy, 2}}) {
    Rig a(env::make(c.id), c.head, 8, 0.1), b(env::make(c.id), c.head, 8, 0.1);
    EXPECT_EQ(a.policy.config().n_inputs, c.n_inputs) << c.id;
    rng::Stream sa = action_stream(3), sb = action_stream(3);
    const EpisodeResult ra = run_episode(*a.env, a.filter, a.policy, as_span(a.theta), 99, sa);
    const long before = spsarl::testing::allocation_count();
    const EpisodeResult rb = run_episode(*b.env, b.filter, b.policy, as_span(b.theta), 99, sb);
    EXPECT_EQ(spsarl::testing::allocation_count() - before, 0) << c.id;
    EXPECT_EQ(ra.total_reward, rb.total_reward) << c.id;
    EXPECT_EQ(ra.steps, rb.steps) << c.id;
    EXPECT_GT(ra.steps, 0) << c.id;
    EXPECT_LE(ra.steps, a.env->max_episode_steps()) << c.id;
    EXPECT_TRUE(std::isfinite(ra.total_reward)) << c.id;
  }
}


// The large-reservoir hot paths: θ± forming, the update, set_theta and the sparse-kernel step
// allocate nothing once their objects exist.
TEST(Rollout, LargeReservoirHotPathsAllocateNothing) {
  const EsnConfig c{.n_inputs = 2, .n_outputs = 3, .reservoir_size = 300, .input_connectivity = 1.0,
                    .reservoir_connectivity = 0.02, .kernel = EsnKernel::kSparse};
  const Eigen::VectorXd theta0 = initial_theta(c, 4);
  optim::SpsaOptions o;
  o.gains = optim::SpsaGains{.l = 1e-3, .c = 0.1, .L = 0, .alpha = 0.602, .gamma = 0.101};
  o.directions = 4;
  o.keep_sparsity = true;
  const optim::Spsa spsa(o, esn_layout(c), theta0);
  Eigen::VectorXd theta = theta0, plus(theta0.size());
  Esn esn(c);
  const std::vector<double> fp{1, 2, 3, 4}, fm{0, 1, 5, 2}, s{0.3, -0.2};
  const long before = spsarl::testing::allocation_count();
  for (std::int64_t k = 0; k < 3; ++k) {
    const optim::Ask a = spsa.ask(k);
    spsa.perturbed(a, 1, -1, theta, plus);
    esn.set_theta({plus.data(), static_cast<std::size_t>(plus.size())});
    esn.reset();
    for (int t = 0; t < 50; ++t) (void)esn.step(s);
    (void)spsa.tell(a, fp, fm, theta);
  }
  EXPECT_EQ(spsarl::testing::allocation_count() - before, 0);
  EXPECT_TRUE(esn.using_sparse());
}

}  // namespace
}  // namespace spsarl::policy
