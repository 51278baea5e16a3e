// The SPSA optimiser: convergence, unbiasedness, variants, sparsity, keyed perturbations,
// divergence handling, determinism and option validation.
#include "spsarl/optim/spsa.hpp"

#include "spsarl/rng/keyed.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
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

}  // namespace
}  // namespace spsarl::optim
