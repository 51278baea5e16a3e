// The trainer loop: determinism, resume equivalence, divergence handling and batch order.
#include "spsarl/train/trainer.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "../support/counting_new.hpp"
#include "spsarl/config/config.hpp"
#include "spsarl/train/algorithm.hpp"
#include "spsarl/train/task_setup.hpp"

namespace spsarl::train {
namespace {

config::Config small_config(std::vector<std::string> sets = {}) {
  const char* text = R"(
[run]
name = "t"
iterations = 12
seed = 5
[env]
id = "CartPole-v1"   # returns vary with θ (MountainCar would give a flat -limit)
max_episode_steps = 100
[policy]
head = "greedy"
reservoir_size = 10
input_connectivity = 1.0
reservoir_connectivity = 0.5
[spsa]
variant = "all"
l = 1e-2
c = 0.1
L = 5
alpha = 0.602
gamma = 0.101
directions = 3
episodes_per_evaluation = 2
)";
  return config::parse_config(text, "test.toml", sets);
}

struct Recorder final : TrainerObserver {
  std::vector<IterationStats> rows;
  std::int64_t stop_after = -1;
  void on_iteration(const IterationStats& s, std::int64_t, const Eigen::VectorXd&) override { rows.push_back(s); }
  bool should_stop() override { return stop_after >= 0 && static_cast<std::int64_t>(rows.size()) >= stop_after; }
};

// Everything but the wall time must match bit for bit.
void expect_same_rows(const std::vector<IterationStats>& a, const std::vector<IterationStats>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(a[i].iteration, b[i].iteration);
    EXPECT_EQ(a[i].l_k, b[i].l_k);
    EXPECT_EQ(a[i].c_k, b[i].c_k);
    EXPECT_EQ(a[i].f_plus, b[i].f_plus);
    EXPECT_EQ(a[i].f_minus, b[i].f_minus);
    EXPECT_EQ(a[i].eval_return, b[i].eval_return);
    EXPECT_EQ(a[i].eval_steps, b[i].eval_steps);
    EXPECT_EQ(a[i].episode_steps, b[i].episode_steps);
    EXPECT_EQ(a[i].active_block, b[i].active_block);
    EXPECT_EQ(a[i].gradient_norm, b[i].gradient_norm);
  }
}

TEST(WorkItems, BatchOrderIsEvalThenDirectionEpisodeSign) {
  const auto items = make_batch(4, 2, 5, 2, 2);
  ASSERT_EQ(items.size(), 2u + 2 * 2 * 2);
  EXPECT_EQ(items[0].sign, Sign::kEvaluation);
  EXPECT_EQ(items[0].iteration, 4);
  EXPECT_EQ(items[1].episode, 1);
  EXPECT_EQ(items[2].sign, Sign::kPlus);
  EXPECT_EQ(items[3].sign, Sign::kMinus);
  EXPECT_EQ(items[3].episode, 0);
  EXPECT_EQ(items[4].episode, 1);
  EXPECT_EQ(items[6].direction, 1);
  EXPECT_TRUE(make_batch(-1, 1, 0, 1, 1).size() == 2u);
}

TEST(EpisodeKeys, CommonRandomNumbersShareThePlusMinusKeys) {
  WorkItem plus{.iteration = 3, .direction = 1, .sign = Sign::kPlus, .episode = 0};
  WorkItem minus = plus;
  minus.sign = Sign::kMinus;
  const auto seed = [](const WorkItem& w, bool crn) {
    return rng::derive_seed(episode_key(9, w, crn, rng::Purpose::kEnvReset));
  };
  EXPECT_EQ(seed(plus, true), seed(minus, true));
  EXPECT_NE(seed(plus, false), seed(minus, false));
  WorkItem other = plus;
  other.episode = 1;
  EXPECT_NE(seed(plus, true), seed(other, true));
}

TEST(Trainer, SameConfigSameBits) {
  const auto cfg = small_config();
  Trainer a = make_trainer(cfg), b = make_trainer(cfg);
  SerialEvaluator ea(runner_spec(cfg)), eb(runner_spec(cfg));
  Recorder ra, rb;
  EXPECT_EQ(a.run(ea, ra).status, RunStatus::kCompleted);
  EXPECT_EQ(b.run(eb, rb).status, RunStatus::kCompleted);
  EXPECT_EQ(ra.rows.size(), 12u);
  expect_same_rows(ra.rows, rb.rows);
  EXPECT_EQ(theta_hash(a.theta()), theta_hash(b.theta()));
  EXPECT_NE(theta_hash(a.theta()), theta_hash(a.theta_initial()));  // it learned something
}

// The loop between two iterations' rows (tell, the plateau rule, ask, the batch, every episode of
// the serial evaluator) reuses its buffers: after the first two iterations, whose batches grow to
// the steady size (iteration 0 has no evaluation episodes to batch), nothing is allocated.
TEST(Trainer, SteadyStateIterationAllocatesNothing) {
  struct AllocationRecorder final : TrainerObserver {
    std::vector<long> counts;
    void on_iteration(const IterationStats&, std::int64_t, const Eigen::VectorXd&) override {
      counts.push_back(spsarl::testing::allocation_count());
    }
    bool should_stop() override { return false; }
  };
  for (const char* variant : {"spsa.variant=\"all\"", "spsa.variant=\"alternating\"", "spsa.variant=\"output\""}) {
    SCOPED_TRACE(variant);
    const auto cfg = small_config({variant, "run.iterations=40", "spsa.plateau_patience=3"});
    Trainer trainer = make_trainer(cfg);
    SerialEvaluator evaluator(runner_spec(cfg));
    AllocationRecorder recorder;
    recorder.counts.reserve(64);  // the recorder itself must not allocate while counting
    ASSERT_EQ(trainer.run(evaluator, recorder).status, RunStatus::kCompleted);
    ASSERT_EQ(recorder.counts.size(), 40u);
    for (std::size_t i = 2; i < recorder.counts.size(); ++i)
      EXPECT_EQ(recorder.counts[i] - recorder.counts[i - 1], 0) << "allocations between rows " << i - 1 << " and " << i;
  }
}

// The counter above sees Eigen's own allocations (aligned_malloc calls std::malloc), not only
// operator new: otherwise the test above could not see a VectorXd temporary.
TEST(Trainer, AllocationCounterSeesEigenTemporaries) {
  if (!spsarl::testing::counts_malloc()) GTEST_SKIP() << "a sanitizer owns malloc: only operator new is counted";
  const Eigen::VectorXd a = Eigen::VectorXd::Ones(64);
  const long before = spsarl::testing::allocation_count();
  const Eigen::VectorXd b = 2.0 * a;  // one heap block
  EXPECT_GT(spsarl::testing::allocation_count(), before);
  EXPECT_EQ(b.sum(), 128.0);
}

TEST(Trainer, DifferentSeedsDiffer) {
  const config::Config ca = small_config(), cb = small_config({"run.seed=6"});
  Trainer a = make_trainer(ca), b = make_trainer(cb);
  SerialEvaluator ea(runner_spec(ca)), eb(runner_spec(cb));
  Recorder ra, rb;
  a.run(ea, ra);
  b.run(eb, rb);
  EXPECT_NE(theta_hash(a.theta()), theta_hash(b.theta()));
}

TEST(Trainer, ResumeFromAnyIterationIsBitIdentical) {
  const auto cfg = small_config();
  Trainer full = make_trainer(cfg);
  SerialEvaluator ef(runner_spec(cfg));
  Recorder rf;
  full.run(ef, rf);
  for (std::int64_t stop : {1, 5, 11}) {
    SCOPED_TRACE(stop);
    Trainer first = make_trainer(cfg);
    SerialEvaluator e1(runner_spec(cfg));
    Recorder r1;
    r1.stop_after = stop;
    const TrainResult part = first.run(e1, r1);
    ASSERT_EQ(part.status, RunStatus::kStopped);
    ASSERT_EQ(part.next_iteration, stop);

    Trainer second = make_trainer(cfg);  // a fresh process: only (k, θ) carried over
    second.restore(part.next_iteration, first.theta());
    SerialEvaluator e2(runner_spec(cfg));
    Recorder r2;
    EXPECT_EQ(second.run(e2, r2).status, RunStatus::kCompleted);
    std::vector<IterationStats> joined = r1.rows;
    joined.insert(joined.end(), r2.rows.begin(), r2.rows.end());
    expect_same_rows(rf.rows, joined);
    EXPECT_EQ(theta_hash(second.theta()), theta_hash(full.theta()));
  }
}

// Wraps an evaluator and poisons one return of one iteration.
struct Poison final : Evaluator {
  Evaluator& inner;
  std::int64_t at;
  double value;
  Poison(Evaluator& e, std::int64_t k, double v) : inner(e), at(k), value(v) {}
  void evaluate(const optim::Spsa& spsa, const optim::Ask& ask, std::span<const WorkItem> items,
                const Eigen::VectorXd& theta, std::span<EpisodeOutcome> out) override {
    inner.evaluate(spsa, ask, items, theta, out);
    for (std::size_t i = 0; i < items.size(); ++i)
      if (items[i].iteration == at && items[i].sign == Sign::kMinus) out[i].total_reward = value;
  }
};

TEST(Trainer, NonFiniteReturnIsAReportedStatusAndThetaStaysFinite) {
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    const auto cfg = small_config();
    Trainer t = make_trainer(cfg);
    SerialEvaluator e(runner_spec(cfg));
    Poison p(e, 4, bad);
    Recorder r;
    const TrainResult res = t.run(p, r);
    EXPECT_EQ(res.status, RunStatus::kDiverged);
    EXPECT_EQ(res.next_iteration, 4);
    EXPECT_THAT(res.message, ::testing::HasSubstr("iteration 4"));
    EXPECT_TRUE(t.theta().allFinite());
    ASSERT_EQ(r.rows.size(), 5u);  // iterations 0-3 plus the diverged one
    EXPECT_TRUE(std::isnan(r.rows.back().eval_return));
  }
}

TEST(Trainer, OutputVariantChangesOnlyTheReadout) {
  const auto cfg = small_config({"spsa.variant=output"});
  Trainer t = make_trainer(cfg);
  SerialEvaluator e(runner_spec(cfg));
  Recorder r;
  t.run(e, r);
  const auto& wa = t.layout().back();
  ASSERT_EQ(wa.name, "W_a");
  EXPECT_EQ(t.theta().head(wa.offset), t.theta_initial().head(wa.offset));
  EXPECT_NE(t.theta().tail(wa.size()), t.theta_initial().tail(wa.size()));
}


// MountainCar with a perturbation far below W_a's entries: no greedy action changes, every
// episode returns -200 and every F⁺ − F⁻ is 0 (experiments/METHOD.md#plateau-escape) until the
// rule has enlarged c_k 64-fold (iteration 6 of seed 3 is the first with a difference).
config::Config plateau_config(std::vector<std::string> sets = {}) {
  const char* text = R"(
[run]
name = "p"
iterations = 40
seed = 3
[env]
id = "MountainCar-v0"
[policy]
head = "greedy"
reservoir_size = 40
input_connectivity = 0.3
reservoir_connectivity = 0.3
output_scaling = 0.1
[spsa]
variant = "all"
l = 1e-3
c = 1e-4
L = 10
directions = 2
plateau_patience = 3
plateau_growth = 4.0
plateau_max_scale = 1e4
)";
  return config::parse_config(text, "plateau.toml", sets);
}

double plain_c_k(const config::Config& c, std::int64_t k) {
  return c.spsa.c / std::pow(static_cast<double>(k) + 1.0, c.spsa.gamma);
}

TEST(TrainerPlateauEscape, GrowsCkOnlyAfterPatienceFlatIterations) {
  const auto cfg = plateau_config();
  Trainer t = make_trainer(cfg);
  SerialEvaluator e(runner_spec(cfg));
  Recorder r;
  ASSERT_EQ(t.run(e, r).status, RunStatus::kCompleted);
  ASSERT_EQ(r.rows.size(), 40u);
  for (std::int64_t k = 0; k < 3; ++k) {  // iterations 0-2 are flat, but the level is still 0
    EXPECT_EQ(r.rows[k].f_plus, r.rows[k].f_minus);
    EXPECT_EQ(r.rows[k].c_k, plain_c_k(cfg, k)) << k;
  }
  EXPECT_EQ(r.rows[3].c_k, 4.0 * plain_c_k(cfg, 3));  // after the 3rd flat iteration: one level
  bool moved = false;
  for (const auto& row : r.rows) moved = moved || row.f_plus != row.f_minus;
  EXPECT_TRUE(moved) << "the enlarged perturbation never found a difference";
  EXPECT_NE(theta_hash(t.theta()), theta_hash(t.theta_initial()));

  // The paper's SPSA (patience 0) on the same run never moves θ.
  const auto off = plateau_config({"spsa.plateau_patience=0"});
  Trainer t0 = make_trainer(off);
  SerialEvaluator e0(runner_spec(off));
  Recorder r0;
  t0.run(e0, r0);
  EXPECT_EQ(theta_hash(t0.theta()), theta_hash(t0.theta_initial()));
  for (std::size_t k = 0; k < r0.rows.size(); ++k) EXPECT_EQ(r0.rows[k].c_k, plain_c_k(off, static_cast<std::int64_t>(k)));
}

TEST(TrainerPlateauEscape, ResumeCarriesTheStateAndIsBitIdentical) {
  const auto cfg = plateau_config();
  Trainer full = make_trainer(cfg);
  SerialEvaluator ef(runner_spec(cfg));
  Recorder rf;
  full.run(ef, rf);
  bool state_mattered = false;
  for (std::int64_t stop : {2, 5, 17, 33}) {
    SCOPED_TRACE(stop);
    SerialEvaluator e1(runner_spec(cfg));
    SpsaAlgorithm first(make_trainer(cfg), e1);
    Recorder r1;
    r1.stop_after = stop;
    ASSERT_EQ(first.run(r1).status, RunStatus::kStopped);
    const StateVectors saved = first.state();  // what the checkpoint holds
    ASSERT_TRUE(saved.contains(SpsaAlgorithm::kPlateauState));

    SerialEvaluator e2(runner_spec(cfg));
    SpsaAlgorithm second(make_trainer(cfg), e2);  // a fresh process
    second.restore(first.next_iteration(), saved);
    Recorder r2;
    EXPECT_EQ(second.run(r2).status, RunStatus::kCompleted);
    std::vector<IterationStats> joined = r1.rows;
    joined.insert(joined.end(), r2.rows.begin(), r2.rows.end());
    expect_same_rows(rf.rows, joined);
    EXPECT_EQ(theta_hash(second.theta()), theta_hash(full.theta()));

    // Without the state the resumed run would differ wherever the rule was active.
    StateVectors theta_only{{"theta", saved.at("theta")}};
    SerialEvaluator e3(runner_spec(cfg));
    SpsaAlgorithm third(make_trainer(cfg), e3);
    third.restore(first.next_iteration(), theta_only);
    Recorder r3;
    third.run(r3);
    if (optim::plateau_state_from(saved.at(SpsaAlgorithm::kPlateauState)) != optim::PlateauState{})
      state_mattered = state_mattered || r3.rows.front().c_k != r2.rows.front().c_k;
  }
  EXPECT_TRUE(state_mattered) << "no stop point had an active plateau state: the test proves nothing";
}

TEST(TrainerPlateauEscape, ARunThatNeverPlateausIsBitIdenticalWithTheRuleOn) {
  const auto off = small_config({"spsa.plateau_patience=0"});
  const auto on = small_config({"spsa.plateau_patience=3"});
  Trainer a = make_trainer(off), b = make_trainer(on);
  SerialEvaluator ea(runner_spec(off)), eb(runner_spec(on));
  Recorder ra, rb;
  a.run(ea, ra);
  b.run(eb, rb);
  expect_same_rows(ra.rows, rb.rows);
  EXPECT_EQ(theta_hash(a.theta()), theta_hash(b.theta()));
  // And its checkpoint is the one it always was when the rule is off.
  SerialEvaluator ec(runner_spec(off));
  EXPECT_EQ(SpsaAlgorithm(make_trainer(off), ec).state().size(), 1u);
}

}  // namespace
}  // namespace spsarl::train

namespace spsarl::train {
namespace {

// Subtracts shift × steps from the training items' returns, as the trainer's survival shift
// does internally.
struct ShiftedReturns final : Evaluator {
  Evaluator& inner;
  double shift;
  ShiftedReturns(Evaluator& e, double s) : inner(e), shift(s) {}
  void evaluate(const optim::Spsa& spsa, const optim::Ask& ask, std::span<const WorkItem> items,
                const Eigen::VectorXd& theta, std::span<EpisodeOutcome> out) override {
    inner.evaluate(spsa, ask, items, theta, out);
    for (std::size_t i = 0; i < items.size(); ++i)
      if (items[i].sign != Sign::kEvaluation) out[i].total_reward -= shift * static_cast<double>(out[i].steps);
  }
};

TEST(Trainer, SurvivalShiftChangesWhatSpsaIsToldAndNothingThatIsLogged) {
  const auto shifted_cfg = small_config({"spsa.survival_shift=0.75"});
  const auto plain_cfg = small_config();
  Trainer shifted = make_trainer(shifted_cfg);
  Trainer by_hand = make_trainer(plain_cfg);
  SerialEvaluator e1(runner_spec(shifted_cfg)), e2(runner_spec(plain_cfg));
  ShiftedReturns wrapped(e2, 0.75);
  Recorder r1, r2;
  shifted.run(e1, r1);
  by_hand.run(wrapped, r2);
  EXPECT_EQ(theta_hash(shifted.theta()), theta_hash(by_hand.theta()));
  ASSERT_EQ(r1.rows.size(), r2.rows.size());
  Trainer plain = make_trainer(plain_cfg);
  Recorder r3;
  SerialEvaluator e3(runner_spec(plain_cfg));
  plain.run(e3, r3);
  EXPECT_NE(theta_hash(shifted.theta()), theta_hash(plain.theta()));
  // The log's F± are the task's returns: the first iteration (same θ_0) logs what plain SPSA logs.
  EXPECT_EQ(r1.rows[0].f_plus, r3.rows[0].f_plus);
  EXPECT_EQ(r1.rows[0].f_minus, r3.rows[0].f_minus);
  EXPECT_EQ(r1.rows[0].eval_return, r2.rows[0].eval_return);  // evaluation keeps the task's reward
}

// Runs `cfg` to its end in two sessions: stopped after `stop_after` iterations, then restored from
// the algorithm's state into a fresh trainer and evaluator (what a checkpoint and --resume do).
struct Resumed {
  StateVectors state;
  std::int64_t next_iteration;
  std::uint64_t theta;
};
Resumed run_with_a_resume(const config::Config& cfg, std::int64_t stop_after) {
  SerialEvaluator e_first(runner_spec(cfg)), e_second(runner_spec(cfg));
  SpsaAlgorithm first(make_trainer(cfg), e_first);
  Recorder r_first;
  r_first.stop_after = stop_after;
  first.run(r_first);
  SpsaAlgorithm second(make_trainer(cfg), e_second);
  second.restore(first.next_iteration(), first.state());
  Recorder r_second;
  second.run(r_second);
  return {second.state(), second.next_iteration(), theta_hash(second.theta())};
}

// Observation normalisation keeps its statistics in the algorithm's state: stopping, saving the
// state and restoring it into a fresh trainer gives the uninterrupted run's θ and statistics.
TEST(Trainer, ObservationNormalisationResumesFromItsState) {
  const auto cfg = small_config({"spsa.normalize_observations=true", "env.observation=full"});
  SerialEvaluator e_full(runner_spec(cfg));
  SpsaAlgorithm full(make_trainer(cfg), e_full);
  Recorder r_full;
  full.run(r_full);
  const StateVectors end = full.state();
  ASSERT_TRUE(end.contains(SpsaAlgorithm::kObservationStats));
  EXPECT_GT(end.at(SpsaAlgorithm::kObservationStats)[0], 100.0);  // the count: every training step

  const Resumed resumed = run_with_a_resume(cfg, 5);
  EXPECT_EQ(resumed.theta, theta_hash(full.theta()));
  const Eigen::VectorXd& a = resumed.state.at(SpsaAlgorithm::kObservationStats);
  const Eigen::VectorXd& b = end.at(SpsaAlgorithm::kObservationStats);
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())));

  // And it changes the run: the same config without it reaches another θ.
  const auto plain_cfg = small_config({"env.observation=full"});
  SerialEvaluator e_plain(runner_spec(plain_cfg));
  SpsaAlgorithm plain(make_trainer(plain_cfg), e_plain);
  Recorder r_plain;
  plain.run(r_plain);
  EXPECT_NE(theta_hash(plain.theta()), theta_hash(full.theta()));
}

// During on_iteration, the algorithm's observation_stats() are those that standardised the
// evaluation episodes of the θ_{k+1} it reports (what θ_best keeps beside it): a fresh evaluator
// given them replays row k's eval_return bit for bit, where the last row's statistics do not.
TEST(Trainer, ObservationStatisticsOfAnIterationReplayItsEvaluation) {
  const auto cfg =
      small_config({"spsa.normalize_observations=true", "env.observation=full", "spsa.evaluation_episodes=3"});
  SerialEvaluator e(runner_spec(cfg));
  SpsaAlgorithm algo(make_trainer(cfg), e);
  struct Snapshots final : TrainerObserver {
    const Algorithm* algo = nullptr;
    std::vector<IterationStats> rows;
    std::vector<Eigen::VectorXd> thetas;
    std::vector<std::vector<double>> stats;
    void on_iteration(const IterationStats& s, std::int64_t, const Eigen::VectorXd& theta_next) override {
      rows.push_back(s);
      thetas.push_back(theta_next);
      stats.push_back(algo->observation_stats()->to_vector());
    }
  } snap;
  snap.algo = &algo;
  ASSERT_NE(algo.observation_stats(), nullptr);
  algo.run(snap);
  ASSERT_EQ(snap.rows.size(), 12u);
  const Trainer ref = make_trainer(cfg);  // its optimiser, for the evaluator's signature
  // Row k's evaluation episodes of θ_{k+1}, run afresh with the statistics of row `with`.
  auto replay = [&](std::size_t k, std::size_t with) {
    SerialEvaluator fresh(runner_spec(cfg));
    const env::ObservationStats st = env::ObservationStats::from_vector(snap.stats[with]);
    EXPECT_GE(st.count(), 2.0);
    std::vector<double> mean(static_cast<std::size_t>(st.dim())), sd(mean.size());
    st.standardisation(cfg.spsa.observation_sd_floor, mean, sd);
    fresh.set_standardisation(mean, sd);
    const auto k_it = static_cast<std::int64_t>(k);
    const std::vector<WorkItem> items = make_batch(k_it, 3, -1, 0, 0);
    std::vector<EpisodeOutcome> out(items.size());
    fresh.evaluate(ref.spsa(), ref.spsa().ask(k_it), items, snap.thetas[k], out);
    return (out[0].total_reward + out[1].total_reward + out[2].total_reward) / 3;
  };
  int differ = 0;
  for (std::size_t k = 0; k < snap.rows.size(); ++k) {
    SCOPED_TRACE(k);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(replay(k, k)), std::bit_cast<std::uint64_t>(snap.rows[k].eval_return));
    if (k + 1 < snap.rows.size() && replay(k, snap.rows.size() - 1) != snap.rows[k].eval_return) ++differ;
  }
  EXPECT_GT(differ, 0);  // the statistics matter: another iteration's give other returns
}

// run.max_env_steps ends the run after the iteration whose perturbed episodes reach the budget;
// the count is part of the state, so a resumed run stops where the uninterrupted one did.
TEST(Trainer, EnvStepBudgetEndsTheRunAndSurvivesAResume) {
  const auto cfg = small_config({"run.iterations=1000", "run.max_env_steps=2500"});
  SerialEvaluator e(runner_spec(cfg));
  SpsaAlgorithm full(make_trainer(cfg), e);
  Recorder r;
  const TrainResult res = full.run(r);
  EXPECT_EQ(res.status, RunStatus::kCompleted);
  EXPECT_THAT(res.message, ::testing::HasSubstr("env-step budget of 2500"));
  std::int64_t before_last = 0, all = 0;
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    const std::int64_t training = r.rows[i].episode_steps - r.rows[i].eval_steps;
    if (i + 1 < r.rows.size()) before_last += training;
    all += training;
  }
  EXPECT_LT(before_last, 2500);  // the budget was not reached one iteration earlier...
  EXPECT_GE(all, 2500);          // ...and was by the last
  EXPECT_EQ(res.next_iteration, static_cast<std::int64_t>(r.rows.size()));

  const Resumed resumed = run_with_a_resume(cfg, 3);
  EXPECT_EQ(resumed.next_iteration, full.next_iteration());
  EXPECT_EQ(resumed.theta, theta_hash(full.theta()));
}

}  // namespace
}  // namespace spsarl::train
