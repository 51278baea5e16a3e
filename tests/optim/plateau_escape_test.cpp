// The plateau-escape rule: when it triggers, what it leaves alone, its state and its use by Spsa.
#include "spsarl/optim/plateau_escape.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <vector>

#include "spsarl/optim/spsa.hpp"

namespace spsarl::optim {
namespace {

using ::testing::HasSubstr;

const std::vector<double> kFlat{-200.0, -200.0};   // two directions, no difference
const std::vector<double> kMoved{-200.0, -187.0};  // the second direction saw a difference

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

PlateauState feed(const PlateauEscape& r, PlateauState s, int flat_iterations) {
  for (int i = 0; i < flat_iterations; ++i) s = r.next(s, kFlat, kFlat);
  return s;
}

TEST(PlateauEscape, TriggersOnlyAfterPatienceFlatIterations) {
  const PlateauEscape r({.patience = 4, .growth = 2.0, .max_scale = 64.0});
  PlateauState s;
  for (int i = 1; i <= 3; ++i) {
    s = r.next(s, kFlat, kFlat);
    EXPECT_EQ(s.flat_streak, i);
    EXPECT_EQ(s.level, 0) << "grew after only " << i << " flat iterations";
  }
  s = r.next(s, kFlat, kFlat);  // the 4th
  EXPECT_EQ(s.level, 1);
  EXPECT_EQ(r.scale(s), 2.0);
  s = r.next(s, kFlat, kFlat);  // every further flat iteration grows once more
  EXPECT_EQ(s.level, 2);
  EXPECT_EQ(r.perturbation(0.05, s), 0.2);
}

TEST(PlateauEscape, LevelIsCappedByMaxScale) {
  const PlateauEscape r({.patience = 1, .growth = 2.0, .max_scale = 100.0});
  EXPECT_EQ(r.max_level(), 6);  // 64 <= 100 < 128
  const PlateauState s = feed(r, {}, 50);
  EXPECT_EQ(s.level, 6);
  EXPECT_EQ(r.scale(s), 64.0);
  EXPECT_EQ(PlateauEscape({.patience = 1, .growth = 3.0, .max_scale = 1.0}).max_level(), 0);
  EXPECT_EQ(PlateauEscape({.patience = 1, .growth = 1.5, .max_scale = 2.25}).max_level(), 2);
}

TEST(PlateauEscape, ADifferenceResetsTheStreakAndShrinksOneLevel) {
  const PlateauEscape r({.patience = 3, .growth = 2.0, .max_scale = 64.0});
  // flat, flat, moved, flat, flat: never 3 in a row, so c_k never grows.
  PlateauState s = feed(r, {}, 2);
  s = r.next(s, kFlat, kMoved);
  EXPECT_EQ(s, PlateauState{});
  s = feed(r, s, 2);
  EXPECT_EQ(s.level, 0);
  // Up to level 3, then every iteration with a difference takes one level back.
  s = feed(r, s, 3);  // the streak is at 2: flat iterations 3, 4, 5 give levels 1, 2, 3
  ASSERT_EQ(s.level, 3);
  for (int want : {2, 1, 0, 0}) {
    s = r.next(s, kFlat, kMoved);
    EXPECT_EQ(s.level, want);
    EXPECT_EQ(s.flat_streak, 0);
  }
}

TEST(PlateauEscape, FlatMeansEveryDirectionWithoutDifference) {
  const PlateauEscape r({.patience = 1, .growth = 2.0, .max_scale = 64.0});
  EXPECT_EQ(r.next({}, std::vector<double>{1.0, 2.0}, std::vector<double>{1.0, 3.0}).level, 0);
  EXPECT_EQ(r.next({}, std::vector<double>{1.0, 2.0}, std::vector<double>{1.0, 2.0}).level, 1);
  // -0 == +0: the estimate (F⁺ − F⁻) δ / 2c is exactly 0 for it as well.
  EXPECT_EQ(r.next({}, std::vector<double>{-0.0}, std::vector<double>{0.0}).level, 1);
  EXPECT_THROW((void)r.next({}, std::vector<double>{1.0}, kFlat), std::invalid_argument);
}

TEST(PlateauEscape, DisabledNeverChangesAnything) {
  const PlateauEscape off({.patience = 0});
  EXPECT_FALSE(off.enabled());
  EXPECT_EQ(feed(off, {}, 100), PlateauState{});
  const double c = 0.1 / std::pow(7.0, 0.101);
  EXPECT_TRUE(same_bits(off.perturbation(c, {}), c));
  // Enabled but at level 0: c_k itself, not c_k * 1.0 recomputed.
  const PlateauEscape on({.patience = 2});
  EXPECT_TRUE(same_bits(on.perturbation(c, PlateauState{.flat_streak = 1, .level = 0}), c));
}

TEST(PlateauEscape, RejectsInvalidOptions) {
  auto message = [](PlateauEscapeOptions o) {
    try {
      PlateauEscape r(o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_THAT(message({.patience = -1}), HasSubstr("patience = -1"));
  EXPECT_THAT(message({.patience = 3, .growth = 1.0}), HasSubstr("growth = 1"));
  EXPECT_THAT(message({.patience = 3, .growth = std::nan("")}), HasSubstr("growth"));
  EXPECT_THAT(message({.patience = 3, .growth = 2.0, .max_scale = 0.5}),
              HasSubstr("max_scale = 0.5"));
  EXPECT_THAT(
      message({.patience = 3, .growth = 2.0, .max_scale = std::numeric_limits<double>::infinity()}),
      HasSubstr("max_scale"));
}

TEST(PlateauEscape, StateRoundTripsThroughACheckpointVector) {
  const PlateauState s{.flat_streak = 123456789, .level = 5};
  EXPECT_EQ(plateau_state_from(to_vector(s)), s);
  Eigen::VectorXd bad(2);
  bad << 1.5, 0.0;
  EXPECT_THROW((void)plateau_state_from(bad), std::invalid_argument);
  bad << -1.0, 0.0;
  EXPECT_THROW((void)plateau_state_from(bad), std::invalid_argument);
  EXPECT_THROW((void)plateau_state_from(Eigen::VectorXd::Zero(3)), std::invalid_argument);
  const PlateauEscape r({.patience = 2, .growth = 2.0, .max_scale = 8.0});
  EXPECT_NO_THROW(r.check(PlateauState{.flat_streak = 9, .level = 3}));
  EXPECT_THROW(r.check(PlateauState{.flat_streak = 9, .level = 4}), std::invalid_argument);
}

// Spsa::ask with a state: only c_k changes, and only off level 0.
TEST(PlateauEscape, SpsaAskScalesOnlyThePerturbation) {
  const BlockLayout layout{Block{"W_s", 0, 2, 2}, Block{"W_a", 4, 1, 2}};
  SpsaOptions o;
  o.gains = SpsaGains{.l = 1e-2, .c = 0.1, .L = 5, .alpha = 0.602, .gamma = 0.101};
  o.variant = Variant::kAlternating;
  o.plateau = {.patience = 2, .growth = 2.0, .max_scale = 64.0};
  const Spsa spsa(o, layout, Eigen::VectorXd::Constant(6, 0.25));
  for (std::int64_t k : {0, 1, 7}) {
    const Ask plain = spsa.ask(k);
    const Ask zero = spsa.ask(k, PlateauState{.flat_streak = 1, .level = 0});
    EXPECT_TRUE(same_bits(zero.c_k, plain.c_k));
    const Ask big = spsa.ask(k, PlateauState{.flat_streak = 4, .level = 3});
    EXPECT_EQ(big.c_k, 8.0 * plain.c_k);
    EXPECT_TRUE(same_bits(big.l_k, plain.l_k));
    EXPECT_EQ(big.active_block, plain.active_block);
    EXPECT_EQ(big.k, k);
  }
}

// A step objective, flat (0) until θ·1 passes 1: plain SPSA never moves, the rule leaves.
TEST(PlateauEscape, EscapesAPlateauPlainSpsaCannotLeave) {
  const BlockLayout layout{Block{"x", 0, 8, 1}};
  auto run = [&](int patience) {
    SpsaOptions o;
    o.gains = SpsaGains{.l = 0.1, .c = 0.05, .L = 0, .alpha = 0.602, .gamma = 0.101};
    o.variant = Variant::kAll;
    o.seed = 3;
    o.plateau = {.patience = patience, .growth = 2.0, .max_scale = 1024.0};
    const Spsa spsa(o, layout, Eigen::VectorXd::Zero(8));
    const auto f = [](const Eigen::VectorXd& x) { return x.sum() > 1.0 ? x.sum() : 0.0; };
    Eigen::VectorXd theta = Eigen::VectorXd::Zero(8), plus(8), minus(8);
    PlateauState s;
    for (std::int64_t k = 0; k < 200; ++k) {
      const Ask a = spsa.ask(k, s);
      spsa.perturbed(a, 0, +1, theta, plus);
      spsa.perturbed(a, 0, -1, theta, minus);
      const std::vector<double> fp{f(plus)}, fm{f(minus)};
      EXPECT_EQ(spsa.tell(a, fp, fm, theta).status, TellStatus::kUpdated);
      s = spsa.plateau_escape().next(s, fp, fm);
    }
    return f(theta);
  };
  EXPECT_EQ(run(0), 0.0);  // θ stays at 0: every estimate is exactly 0
  EXPECT_GT(run(5), 1.0);
}

}  // namespace
}  // namespace spsarl::optim
