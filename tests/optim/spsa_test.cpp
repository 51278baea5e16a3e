// The SPSA optimiser: convergence, unbiasedness, variants, sparsity, keyed perturbations,
// divergence handling, determinism and option validation.
#include "spsarl/optim/spsa.hpp"

#include "spsarl/rng/keyed.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <span>
#include <string>
#include <stdexcept>
#include <vector>

namespace spsarl::optim {
namespace {

using ::testing::HasSubstr;

// An ESN-shaped layout: W_s 4x3, W_h 4x4, W_a 2x4 (36 entries).
BlockLayout esn_layout() {
  return {Block{"W_s", 0, 4, 3}, Block{"W_h", 12, 4, 4}, Block{"W_a", 28, 2, 4}};
}

// One block of n entries.
BlockLayout flat_layout(Eigen::Index n) { return {Block{"x", 0, n, 1}}; }

Eigen::VectorXd keyed_uniform(Eigen::Index n, std::uint64_t seed, double lo, double hi) {
  rng::Stream s(rng::Key{.run_seed = seed, .purpose = rng::Purpose::kTest, .iteration = 12345});
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = s.uniform(lo, hi);
  return v;
}

bool same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

// F(θ) = -||θ - θ*||² + sigma * N(0,1), the noise keyed by (seed, k, j, sign) like an episode.
struct NoisyQuadratic {
  Eigen::VectorXd optimum;
  double sigma;
  std::uint64_t seed;
  [[nodiscard]] double operator()(const Eigen::VectorXd& theta, std::int64_t k, int j, int sign) const {
    rng::Stream s(rng::Key{.run_seed = seed,
                           .purpose = rng::Purpose::kTest,
                           .iteration = static_cast<std::uint64_t>(k),
                           .direction = static_cast<std::uint64_t>(j),
                           .sign = sign > 0 ? 0u : 1u});
    return -(theta - optimum).squaredNorm() + sigma * s.normal();
  }
};

// One full iteration, evaluated serially; returns the tell result.
TellResult step(const Spsa& spsa, const NoisyQuadratic& f, std::int64_t k, Eigen::VectorXd& theta) {
  const Ask a = spsa.ask(k);
  const int n = spsa.options().directions;
  std::vector<double> fp(static_cast<std::size_t>(n)), fm(static_cast<std::size_t>(n));
  Eigen::VectorXd work(theta.size());
  for (int j = 0; j < n; ++j) {
    spsa.perturbed(a, j, +1, theta, work);
    fp[static_cast<std::size_t>(j)] = f(work, k, j, +1);
    spsa.perturbed(a, j, -1, theta, work);
    fm[static_cast<std::size_t>(j)] = f(work, k, j, -1);
  }
  return spsa.tell(a, fp, fm, theta);
}

// ---------------------------------------------------------------------------------------------
// Convergence on a noisy quadratic.

double distance_ratio(int directions, double l, std::uint64_t seed, int iterations) {
  constexpr Eigen::Index kDim = 20;
  const NoisyQuadratic f{keyed_uniform(kDim, seed + 1000, -1.0, 1.0), 0.01, seed + 2000};
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(kDim);
  SpsaOptions opt;
  opt.gains = SpsaGains{.l = l, .c = 0.1, .L = 10.0};
  opt.directions = directions;
  opt.seed = seed;
  const Spsa spsa(opt, flat_layout(kDim), theta);
  const double d0 = (theta - f.optimum).norm();
  for (int k = 0; k < iterations; ++k) {
    const TellResult r = step(spsa, f, k, theta);
    EXPECT_EQ(r.status, TellStatus::kUpdated) << r.reason;
  }
  return d0 / (theta - f.optimum).norm();
}

// Spall's conditions hold (alpha = 0.602, gamma = 0.101): after 300 iterations the distance to
// θ* has shrunk at least 10× for every seed tried (measured: 20× to 31×). l = 0.1 gives
// l_0 = 0.1 / 11^0.602 ≈ 0.024 ≈ 1/(2p), the step that contracts E||θ - θ*||² fastest for a
// p = 20 dimensional quadratic with one Rademacher direction.
TEST(SpsaConvergence, NoisyQuadraticOneDirection) {
  for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    const double ratio = distance_ratio(1, 0.1, seed, 300);
    EXPECT_GE(ratio, 10.0) << "seed " << seed;
  }
}

// Four directions average four estimates: lower variance allows a larger step, and the same
// 10× shrink is reached in a third of the iterations (measured: 80× to 114×).
TEST(SpsaConvergence, NoisyQuadraticFourDirections) {
  for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    const double ratio = distance_ratio(4, 0.3, seed, 100);
    EXPECT_GE(ratio, 10.0) << "seed " << seed;
  }
}

// ---------------------------------------------------------------------------------------------
// Unbiasedness: on a quadratic F(θ) = -||θ - θ*||² + e the two-sided Rademacher estimate is
// g_i = δ_i (δ·∇f) + δ_i (e⁺ - e⁻) / (2c) (the second-order terms cancel exactly), so
// E[g] = ∇f and Var[g_i] = Σ_{m≠i} (∇f_m)² + σ²/(2c²). The mean of M independent estimates
// must be within 5 standard errors sqrt(Var[g_i] / M) of ∇f_i on every coordinate.

void expect_within_five_standard_errors(const Eigen::VectorXd& mean, const Eigen::VectorXd& grad,
                                        double sigma, double c, int m) {
  for (Eigen::Index i = 0; i < grad.size(); ++i) {
    const double var = grad.squaredNorm() - grad[i] * grad[i] + sigma * sigma / (2.0 * c * c);
    const double se = std::sqrt(var / m);
    EXPECT_LE(std::abs(mean[i] - grad[i]), 5.0 * se) << "coordinate " << i;
  }
}

TEST(SpsaGradient, MeanOverManyDirectionsIsTheTrueGradient) {
  constexpr Eigen::Index kDim = 20;
  constexpr int kDirections = 4000;
  constexpr double kSigma = 0.05, kC = 0.1;
  const NoisyQuadratic f{keyed_uniform(kDim, 77, -1.0, 1.0), kSigma, 78};
  const Eigen::VectorXd theta = keyed_uniform(kDim, 79, -0.5, 0.5);
  const Eigen::VectorXd grad = -2.0 * (theta - f.optimum);
  SpsaOptions opt;
  opt.gains = SpsaGains{.l = 1.0, .c = kC, .L = 0.0};
  opt.directions = kDirections;
  opt.seed = 80;
  const Spsa spsa(opt, flat_layout(kDim), theta);
  const Ask a = spsa.ask(0);
  ASSERT_EQ(a.c_k, kC);
  std::vector<double> fp(kDirections), fm(kDirections);
  Eigen::VectorXd work(kDim);
  for (int j = 0; j < kDirections; ++j) {
    spsa.perturbed(a, j, +1, theta, work);
    fp[static_cast<std::size_t>(j)] = f(work, 0, j, +1);
    spsa.perturbed(a, j, -1, theta, work);
    fm[static_cast<std::size_t>(j)] = f(work, 0, j, -1);
  }
  Eigen::VectorXd mean(kDim);
  spsa.gradient(a, fp, fm, mean);  // the N-direction average is the mean of N estimates
  expect_within_five_standard_errors(mean, grad, kSigma, kC, kDirections);

  // tell applies exactly θ += l_k g.
  Eigen::VectorXd updated = theta;
  const TellResult r = spsa.tell(a, fp, fm, updated);
  ASSERT_EQ(r.status, TellStatus::kUpdated);
  EXPECT_TRUE(same_bits(updated, (theta + a.l_k * mean).eval()));
  EXPECT_DOUBLE_EQ(r.gradient_norm, mean.norm());
  EXPECT_DOUBLE_EQ(r.step_norm, (a.l_k * mean).norm());
}

TEST(SpsaGradient, MeanOverManyIterationsWithFixedCIsTheTrueGradient) {
  constexpr Eigen::Index kDim = 20;
  constexpr int kIterations = 4000;
  constexpr double kSigma = 0.05, kC = 0.2;
  const NoisyQuadratic f{keyed_uniform(kDim, 81, -1.0, 1.0), kSigma, 82};
  const Eigen::VectorXd theta = keyed_uniform(kDim, 83, -0.5, 0.5);
  const Eigen::VectorXd grad = -2.0 * (theta - f.optimum);
  SpsaOptions opt;
  opt.gains = SpsaGains{.l = 1.0, .c = kC, .L = 0.0, .alpha = 0.0, .gamma = 0.0};  // fixed c_k
  opt.seed = 84;
  const Spsa spsa(opt, flat_layout(kDim), theta);
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(kDim), g(kDim), work(kDim);
  for (std::int64_t k = 0; k < kIterations; ++k) {
    const Ask a = spsa.ask(k);
    spsa.perturbed(a, 0, +1, theta, work);
    const double fp = f(work, k, 0, +1);
    spsa.perturbed(a, 0, -1, theta, work);
    const double fm = f(work, k, 0, -1);
    spsa.gradient(a, std::span<const double>(&fp, 1), std::span<const double>(&fm, 1), g);
    sum += g;
  }
  expect_within_five_standard_errors(sum / kIterations, grad, kSigma, kC, kIterations);
}

// Without noise one estimate is exact along the perturbation: δ·g = p (δ·∇f) for δ = ±1.
TEST(SpsaGradient, SingleEstimateMatchesFormula) {
  constexpr Eigen::Index kDim = 7;
  const NoisyQuadratic f{keyed_uniform(kDim, 85, -1.0, 1.0), 0.0, 86};
  const Eigen::VectorXd theta = Eigen::VectorXd::Zero(kDim);
  SpsaOptions opt;
  opt.gains = SpsaGains{.l = 1.0, .c = 0.25, .L = 0.0};
  const Spsa spsa(opt, flat_layout(kDim), theta);
  const Ask a = spsa.ask(3);
  Eigen::VectorXd d(kDim), plus(kDim), minus(kDim), g(kDim);
  spsa.delta(a, 0, d);
  spsa.perturbed(a, 0, +1, theta, plus);
  spsa.perturbed(a, 0, -1, theta, minus);
  const double fp = f(plus, 3, 0, +1), fm = f(minus, 3, 0, -1);
  spsa.gradient(a, std::span<const double>(&fp, 1), std::span<const double>(&fm, 1), g);
  for (Eigen::Index i = 0; i < kDim; ++i) EXPECT_EQ(g[i], (fp - fm) / (2.0 * a.c_k * d[i]));
}

// ---------------------------------------------------------------------------------------------
// Variants touch only their blocks.

// Which entries of θ a tell with generic returns changes.
std::vector<bool> changed_by_tell(const Spsa& spsa, std::int64_t k, const Eigen::VectorXd& theta0) {
  const Ask a = spsa.ask(k);
  // F⁺_j - F⁻_j = 3^j: no signed sum of the directions' terms is zero, so every active entry moves.
  const auto n = static_cast<std::size_t>(spsa.options().directions);
  std::vector<double> fp(n), fm(n, -0.5);
  for (std::size_t j = 0; j < n; ++j) fp[j] = -0.5 + std::pow(3.0, static_cast<double>(j));
  Eigen::VectorXd theta = theta0;
  EXPECT_EQ(spsa.tell(a, fp, fm, theta).status, TellStatus::kUpdated);
  std::vector<bool> changed(static_cast<std::size_t>(theta.size()));
  for (Eigen::Index i = 0; i < theta.size(); ++i) changed[static_cast<std::size_t>(i)] = !same_bits(theta[i], theta0[i]);
  return changed;
}

// Asserts that exactly the entries of the blocks in `active` are perturbed and updated.
void expect_only_blocks(const Spsa& spsa, std::int64_t k, const std::vector<int>& active,
                        const Eigen::VectorXd& theta0) {
  const Ask a = spsa.ask(k);
  EXPECT_EQ(spsa.active_blocks(a), active) << "k = " << k;
  const std::vector<bool> changed = changed_by_tell(spsa, k, theta0);
  Eigen::VectorXd d(theta0.size());
  spsa.delta(a, 0, d);
  Eigen::Index n_active = 0;
  for (int b = 0; b < spsa.block_count(); ++b) {
    const Block& blk = spsa.layout()[static_cast<std::size_t>(b)];
    const bool want = std::find(active.begin(), active.end(), b) != active.end();
    if (want) n_active += blk.size();
    for (Eigen::Index i = blk.offset; i < blk.offset + blk.size(); ++i) {
      EXPECT_EQ(changed[static_cast<std::size_t>(i)], want) << "k = " << k << " block " << blk.name << " entry " << i;
      if (want) {
        EXPECT_TRUE(d[i] == 1.0 || d[i] == -1.0) << "entry " << i;
      } else {
        EXPECT_EQ(d[i], 0.0) << "entry " << i;
      }
    }
  }
  EXPECT_EQ(spsa.active_count(a), n_active);
}

SpsaOptions variant_options(Variant v) {
  SpsaOptions opt;
  opt.gains = SpsaGains{.l = 0.01, .c = 0.1, .L = 10.0};
  opt.variant = v;
  opt.directions = 2;
  opt.seed = 11;
  return opt;
}

TEST(SpsaVariants, OutputTouchesOnlyWa) {
  const Eigen::VectorXd theta0 = keyed_uniform(36, 12, -0.5, 0.5);
  const Spsa spsa(variant_options(Variant::kOutput), esn_layout(), theta0);
  EXPECT_EQ(spsa.output_block_index(), 2);
  for (std::int64_t k = 0; k < 6; ++k) {
    EXPECT_EQ(spsa.ask(k).active_block, 2);
    expect_only_blocks(spsa, k, {2}, theta0);
  }
}

TEST(SpsaVariants, OutputBlockIsConfigurable) {
  const Eigen::VectorXd theta0 = keyed_uniform(36, 12, -0.5, 0.5);
  SpsaOptions opt = variant_options(Variant::kOutput);
  opt.output_block = "W_h";
  const Spsa spsa(opt, esn_layout(), theta0);
  for (std::int64_t k = 0; k < 3; ++k) expect_only_blocks(spsa, k, {1}, theta0);
}

TEST(SpsaVariants, AllTouchesEveryBlock) {
  const Eigen::VectorXd theta0 = keyed_uniform(36, 12, -0.5, 0.5);
  const Spsa spsa(variant_options(Variant::kAll), esn_layout(), theta0);
  for (std::int64_t k = 0; k < 6; ++k) {
    EXPECT_EQ(spsa.ask(k).active_block, -1);
    expect_only_blocks(spsa, k, {0, 1, 2}, theta0);
  }
}

TEST(SpsaVariants, AlternatingCyclesWsWhWaOnOneCounter) {
  const Eigen::VectorXd theta0 = keyed_uniform(36, 12, -0.5, 0.5);
  const Spsa spsa(variant_options(Variant::kAlternating), esn_layout(), theta0);
  for (std::int64_t k = 0; k < 9; ++k) {
    const int b = static_cast<int>(k % 3);
    EXPECT_EQ(spsa.ask(k).active_block, b);
    expect_only_blocks(spsa, k, {b}, theta0);
  }
}

TEST(SpsaVariants, AlternatingRandomIsKeyedAndCoversAllBlocks) {
  const Eigen::VectorXd theta0 = keyed_uniform(36, 12, -0.5, 0.5);
  SpsaOptions opt = variant_options(Variant::kAlternating);
  opt.schedule = BlockSchedule::kRandom;
  const Spsa a(opt, esn_layout(), theta0), b(opt, esn_layout(), theta0);
  opt.seed = 12;
  const Spsa other(opt, esn_layout(), theta0);
  constexpr int kIterations = 300;
  int counts[3] = {0, 0, 0};
  int differ = 0;
  for (std::int64_t k = 0; k < kIterations; ++k) {
    const int blk = a.ask(k).active_block;
    ASSERT_GE(blk, 0);
    ASSERT_LT(blk, 3);
    EXPECT_EQ(b.ask(k).active_block, blk);  // same seed, same schedule
    ++counts[blk];
    if (other.ask(k).active_block != blk) ++differ;
  }
  // Each block expects 100 ± 8.2 (binomial sd); 60 is ~5 sd below.
  for (int c : counts) EXPECT_GE(c, 60);
  EXPECT_GT(differ, 0);  // another seed gives another schedule
  for (std::int64_t k = 0; k < 6; ++k) expect_only_blocks(a, k, {a.ask(k).active_block}, theta0);
}

// ---------------------------------------------------------------------------------------------
// keep_sparsity.

// θ0 with zeros in every block, one of them -0.0.
Eigen::VectorXd sparse_theta0() {
  Eigen::VectorXd t = keyed_uniform(36, 13, -0.5, 0.5);
  for (Eigen::Index i = 0; i < t.size(); i += 3) t[i] = 0.0;
  t[4] = -0.0;
  return t;
}

// Runs 200 iterations with keyed random returns; returns the final θ.
Eigen::VectorXd run_random_returns(const Spsa& spsa, Eigen::VectorXd theta, int iterations) {
  const auto n = static_cast<std::size_t>(spsa.options().directions);
  std::vector<double> fp(n), fm(n);
  for (std::int64_t k = 0; k < iterations; ++k) {
    rng::Stream s(rng::Key{.run_seed = 14, .purpose = rng::Purpose::kTest, .iteration = static_cast<std::uint64_t>(k)});
    for (std::size_t j = 0; j < n; ++j) {
      fp[j] = s.normal();
      fm[j] = s.normal();
    }
    EXPECT_EQ(spsa.tell(spsa.ask(k), fp, fm, theta).status, TellStatus::kUpdated);
  }
  return theta;
}

TEST(SpsaSparsity, KeepSparsityKeepsZerosExactlyZero) {
  const Eigen::VectorXd theta0 = sparse_theta0();
  for (Variant v : {Variant::kAll, Variant::kAlternating, Variant::kOutput}) {
    SpsaOptions opt = variant_options(v);
    opt.keep_sparsity = true;
    const Spsa spsa(opt, esn_layout(), theta0);
    Eigen::Index nonzeros = 0;
    for (Eigen::Index i = 0; i < 36; ++i) nonzeros += theta0[i] != 0.0 ? 1 : 0;
    if (v == Variant::kAll) {
      EXPECT_EQ(spsa.active_count(spsa.ask(0)), nonzeros);
    }
    Eigen::VectorXd d(36);
    spsa.delta(spsa.ask(0), 1, d);
    const Eigen::VectorXd theta = run_random_returns(spsa, theta0, 200);
    for (Eigen::Index i = 0; i < 36; ++i) {
      if (theta0[i] == 0.0) {
        EXPECT_TRUE(same_bits(theta[i], theta0[i])) << to_string(v) << " entry " << i;  // keeps -0.0
        EXPECT_FALSE(spsa.in_pattern(i));
        EXPECT_EQ(d[i], 0.0);
      } else {
        EXPECT_TRUE(spsa.in_pattern(i));
      }
    }
    if (v == Variant::kAll) {
      for (Eigen::Index i = 0; i < 36; ++i) {
        if (theta0[i] != 0.0) {
          EXPECT_NE(theta[i], theta0[i]) << "entry " << i;
        }
      }
    }
  }
}

TEST(SpsaSparsity, WithoutKeepSparsityZerosChange) {
  const Eigen::VectorXd theta0 = sparse_theta0();
  const Spsa spsa(variant_options(Variant::kAll), esn_layout(), theta0);
  EXPECT_EQ(spsa.active_count(spsa.ask(0)), 36);
  const Eigen::VectorXd theta = run_random_returns(spsa, theta0, 200);
  for (Eigen::Index i = 0; i < 36; ++i) {
    EXPECT_TRUE(spsa.in_pattern(i));
    if (theta0[i] == 0.0) {
      EXPECT_NE(theta[i], 0.0) << "entry " << i;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// delta is a pure function of (seed, k, j).

TEST(SpsaDelta, PureFunctionOfSeedIterationDirection) {
  const Eigen::VectorXd theta0 = keyed_uniform(36, 15, -0.5, 0.5);
  SpsaOptions opt = variant_options(Variant::kAll);
  opt.directions = 3;
  const Spsa spsa(opt, esn_layout(), theta0);
  const Spsa twin(opt, esn_layout(), keyed_uniform(36, 16, -0.5, 0.5));  // θ0 values do not matter
  opt.seed += 1;
  const Spsa reseeded(opt, esn_layout(), theta0);
  Eigen::VectorXd d(36), again(36), other(36);
  for (std::int64_t k : {0, 1, 17, 1000000}) {
    for (int j = 0; j < 3; ++j) {
      spsa.delta(spsa.ask(k), j, d);
      spsa.delta(spsa.ask(k), j, again);
      EXPECT_TRUE(same_bits(d, again));
      twin.delta(twin.ask(k), j, again);
      EXPECT_TRUE(same_bits(d, again));
      for (Eigen::Index i = 0; i < 36; ++i) EXPECT_TRUE(d[i] == 1.0 || d[i] == -1.0);
      for (int j2 = 0; j2 < j; ++j2) {
        spsa.delta(spsa.ask(k), j2, other);
        EXPECT_FALSE(same_bits(d, other)) << "k " << k << " directions " << j << ", " << j2;
      }
      spsa.delta(spsa.ask(k + 1), j, other);
      EXPECT_FALSE(same_bits(d, other));
      reseeded.delta(reseeded.ask(k), j, other);
      EXPECT_FALSE(same_bits(d, other));
    }
  }
  // Entry i always takes bit i of the stream: a variant only masks delta, never shifts it.
  const Spsa output(variant_options(Variant::kOutput), esn_layout(), theta0);
  SpsaOptions all_opt = variant_options(Variant::kAll);
  const Spsa all(all_opt, esn_layout(), theta0);
  all.delta(all.ask(5), 1, d);
  output.delta(output.ask(5), 1, other);
  EXPECT_TRUE(same_bits(Eigen::VectorXd(d.tail(8)), Eigen::VectorXd(other.tail(8))));
}

TEST(SpsaDelta, PerturbedIsThetaPlusMinusCkDelta) {
  const Eigen::VectorXd theta0 = keyed_uniform(36, 17, -0.5, 0.5);
  const Spsa spsa(variant_options(Variant::kAlternating), esn_layout(), theta0);
  Eigen::VectorXd d(36), plus(36), minus(36);
  for (std::int64_t k = 0; k < 4; ++k) {
    const Ask a = spsa.ask(k);
    spsa.delta(a, 1, d);
    spsa.perturbed(a, 1, +1, theta0, plus);
    spsa.perturbed(a, 1, -1, theta0, minus);
    for (Eigen::Index i = 0; i < 36; ++i) {
      if (d[i] == 0.0) {
        EXPECT_TRUE(same_bits(plus[i], theta0[i]));
        EXPECT_TRUE(same_bits(minus[i], theta0[i]));
      } else {
        EXPECT_EQ(plus[i], theta0[i] + a.c_k * d[i]);
        EXPECT_EQ(minus[i], theta0[i] - a.c_k * d[i]);
      }
    }
  }
  EXPECT_THROW(spsa.perturbed(spsa.ask(0), 0, 0, theta0, plus), std::invalid_argument);
  EXPECT_THROW(spsa.perturbed(spsa.ask(0), 2, 1, theta0, plus), std::invalid_argument);  // directions = 2
  Eigen::VectorXd small(35);
  EXPECT_THROW(spsa.delta(spsa.ask(0), 0, small), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Divergence.

TEST(SpsaDivergence, NonFiniteReturnLeavesThetaUntouched) {
  const Eigen::VectorXd theta0 = keyed_uniform(36, 18, -0.5, 0.5);
  SpsaOptions opt = variant_options(Variant::kAll);
  opt.directions = 4;
  const Spsa spsa(opt, esn_layout(), theta0);
  const Ask a = spsa.ask(7);
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  struct Case {
    std::vector<double> fp, fm;
    std::string want;
  };
  const std::vector<Case> cases = {
      {{1, 2, kNaN, 4}, {0, 0, 0, 0}, "direction 2 sign +"},
      {{1, 2, 3, 4}, {0, kInf, 0, 0}, "direction 1 sign -"},
      {{-kInf, 2, 3, 4}, {0, 0, 0, 0}, "direction 0 sign +"},
      {{1, 2, 3, 4}, {0, 0, 0, kNaN}, "direction 3 sign -"},
  };
  for (const Case& c : cases) {
    Eigen::VectorXd theta = theta0;
    const TellResult r = spsa.tell(a, c.fp, c.fm, theta);
    EXPECT_EQ(r.status, TellStatus::kDiverged);
    EXPECT_THAT(r.reason, HasSubstr(c.want));
    EXPECT_TRUE(same_bits(theta, theta0));
  }
}

TEST(SpsaDivergence, NonFiniteUpdateLeavesThetaUntouched) {
  Eigen::VectorXd theta0 = keyed_uniform(36, 19, -0.5, 0.5);
  theta0[30] = std::numeric_limits<double>::max();
  SpsaOptions opt = variant_options(Variant::kAll);
  opt.directions = 1;
  const Spsa spsa(opt, esn_layout(), theta0);
  const std::vector<double> fp = {1e300}, fm = {-1e300};  // finite returns, step ~1e298 overflows θ_30
  Eigen::VectorXd theta = theta0;
  const TellResult r = spsa.tell(spsa.ask(0), fp, fm, theta);
  EXPECT_EQ(r.status, TellStatus::kDiverged);
  EXPECT_THAT(r.reason, HasSubstr("theta[30] (W_a) non-finite"));
  EXPECT_TRUE(same_bits(theta, theta0));
}

// ---------------------------------------------------------------------------------------------
// Determinism: the MPI design needs identical θ from identical inputs, whatever the order in
// which perturbations were evaluated.

TEST(SpsaDeterminism, TwoOptimisersGiveBitIdenticalThetaSequences) {
  const Eigen::VectorXd theta0 = sparse_theta0();
  SpsaOptions opt = variant_options(Variant::kAlternating);
  opt.schedule = BlockSchedule::kRandom;
  opt.directions = 3;
  opt.keep_sparsity = true;
  const Spsa a(opt, esn_layout(), theta0), b(opt, esn_layout(), theta0);
  const NoisyQuadratic f{keyed_uniform(36, 20, -1.0, 1.0), 0.1, 21};
  Eigen::VectorXd ta = theta0, tb = theta0, work(36);
  std::vector<double> fp(3), fm(3);
  for (std::int64_t k = 0; k < 100; ++k) {
    ASSERT_EQ(step(a, f, k, ta).status, TellStatus::kUpdated);
    // b evaluates the directions in reverse order, as another rank assignment might.
    const Ask ask = b.ask(k);
    for (int j = 2; j >= 0; --j) {
      b.perturbed(ask, j, -1, tb, work);
      fm[static_cast<std::size_t>(j)] = f(work, k, j, -1);
      b.perturbed(ask, j, +1, tb, work);
      fp[static_cast<std::size_t>(j)] = f(work, k, j, +1);
    }
    ASSERT_EQ(b.tell(ask, fp, fm, tb).status, TellStatus::kUpdated);
    ASSERT_TRUE(same_bits(ta, tb)) << "iteration " << k;
  }
  EXPECT_FALSE(same_bits(ta, theta0));
}

// ---------------------------------------------------------------------------------------------
// Option validation and names.

std::string construction_error(const SpsaOptions& opt, const BlockLayout& layout, const Eigen::VectorXd& theta0) {
  try {
    const Spsa spsa(opt, layout, theta0);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no exception";
}

TEST(SpsaOptionsValidation, ClearMessages) {
  const Eigen::VectorXd theta0 = keyed_uniform(36, 22, -0.5, 0.5);
  const SpsaOptions good = variant_options(Variant::kOutput);
  EXPECT_EQ(construction_error(good, esn_layout(), theta0), "no exception");

  SpsaOptions o = good;
  o.directions = 0;
  EXPECT_THAT(construction_error(o, esn_layout(), theta0), HasSubstr("directions = 0"));
  o = good;
  o.gains.l = 0.0;
  EXPECT_THAT(construction_error(o, esn_layout(), theta0), HasSubstr("gain l = 0"));
  o = good;
  o.gains.l = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(construction_error(o, esn_layout(), theta0), HasSubstr("gain l = nan"));
  o = good;
  o.gains.c = -0.1;
  EXPECT_THAT(construction_error(o, esn_layout(), theta0), HasSubstr("gain c = -0.1"));
  o = good;
  o.gains.c = std::numeric_limits<double>::infinity();
  EXPECT_THAT(construction_error(o, esn_layout(), theta0), HasSubstr("gain c = inf"));
  o = good;
  o.gains.L = -1.0;
  EXPECT_THAT(construction_error(o, esn_layout(), theta0), HasSubstr("gain L = -1"));
  o = good;
  o.gains.alpha = -0.5;
  EXPECT_THAT(construction_error(o, esn_layout(), theta0), HasSubstr("gain alpha"));
  o = good;
  o.gains.gamma = std::numeric_limits<double>::infinity();
  EXPECT_THAT(construction_error(o, esn_layout(), theta0), HasSubstr("gain gamma"));
  o = good;
  o.output_block = "W_out";
  EXPECT_THAT(construction_error(o, esn_layout(), theta0),
              HasSubstr("output block 'W_out' is not in the layout (blocks: W_s, W_h, W_a)"));
  o.variant = Variant::kAll;  // output_block only matters for output_spsa
  EXPECT_EQ(construction_error(o, esn_layout(), theta0), "no exception");

  EXPECT_THAT(construction_error(good, esn_layout(), Eigen::VectorXd::Zero(35)),
              HasSubstr("theta0 has 35 entries but the layout has 36"));
  Eigen::VectorXd bad = theta0;
  bad[3] = std::numeric_limits<double>::infinity();
  EXPECT_THAT(construction_error(good, esn_layout(), bad), HasSubstr("non-finite"));
  BlockLayout gap = esn_layout();
  gap[1].offset = 13;
  EXPECT_THAT(construction_error(good, gap, theta0), HasSubstr("not contiguous"));
  BlockLayout dup = esn_layout();
  dup[1].name = "W_s";
  EXPECT_THAT(construction_error(good, dup, theta0), HasSubstr("'W_s' twice"));
  EXPECT_THAT(construction_error(good, BlockLayout{}, Eigen::VectorXd()), HasSubstr("non-empty"));
}

TEST(SpsaOptionsValidation, CallArgumentsAreChecked) {
  const Eigen::VectorXd theta0 = keyed_uniform(36, 23, -0.5, 0.5);
  const Spsa spsa(variant_options(Variant::kAll), esn_layout(), theta0);  // 2 directions
  EXPECT_THROW((void)spsa.ask(-1), std::invalid_argument);
  Eigen::VectorXd theta = theta0;
  const std::vector<double> one = {1.0}, two = {1.0, 2.0};
  EXPECT_THROW((void)spsa.tell(spsa.ask(0), one, two, theta), std::invalid_argument);
  Eigen::VectorXd short_theta(10);
  EXPECT_THROW((void)spsa.tell(spsa.ask(0), two, two, short_theta), std::invalid_argument);
  Ask forged = spsa.ask(0);
  forged.active_block = 3;
  EXPECT_THROW((void)spsa.tell(forged, two, two, theta), std::invalid_argument);
  EXPECT_TRUE(same_bits(theta, theta0));
}

TEST(SpsaNames, ParseAndPrintVariantsAndSchedules) {
  EXPECT_EQ(parse_variant("output"), Variant::kOutput);
  EXPECT_EQ(parse_variant("all"), Variant::kAll);
  EXPECT_EQ(parse_variant("alternating"), Variant::kAlternating);
  for (Variant v : {Variant::kOutput, Variant::kAll, Variant::kAlternating}) EXPECT_EQ(parse_variant(to_string(v)), v);
  // One spelling, the config's: the paper's names and other cases are refused, as spsa.variant does.
  for (const char* alias : {"output_spsa", "all_spsa", "ALL_SPSA", "alternating_spsa", "All"})
    EXPECT_THROW((void)parse_variant(alias), std::invalid_argument) << alias;
  try {
    (void)parse_variant("both");
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("'both'"));
    EXPECT_THAT(e.what(), HasSubstr("output, all, alternating"));
  }
  EXPECT_THROW((void)parse_variant("_spsa"), std::invalid_argument);
  EXPECT_THROW((void)parse_variant(""), std::invalid_argument);

  EXPECT_EQ(parse_schedule("cyclic"), BlockSchedule::kCyclic);
  EXPECT_EQ(parse_schedule("random"), BlockSchedule::kRandom);
  EXPECT_THROW((void)parse_schedule("Random"), std::invalid_argument);
  EXPECT_EQ(to_string(BlockSchedule::kCyclic), "cyclic");
  EXPECT_EQ(to_string(BlockSchedule::kRandom), "random");
  try {
    (void)parse_schedule("shuffled");
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("cyclic, random"));
  }
}

}  // namespace
}  // namespace spsarl::optim
