// The keyed RNG: draws are pure functions of their key, and different keys differ.
#include "spsarl/rng/keyed.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace spsarl::rng {
namespace {

TEST(KeyedStream, SameKeySameNumbers) {
  const Key k{.run_seed = 7, .purpose = Purpose::kDelta, .iteration = 3, .direction = 2};
  Stream a(k), b(k);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.next_u64(), b.next_u64());
}

TEST(KeyedStream, EveryCoordinateChangesTheStream) {
  const Key base{.run_seed = 7, .purpose = Purpose::kAction, .iteration = 3, .direction = 2, .sign = 1, .episode = 4};
  std::set<std::uint64_t> firsts{derive_seed(base)};
  Key k = base; k.run_seed = 8; firsts.insert(derive_seed(k));
  k = base; k.purpose = Purpose::kDelta; firsts.insert(derive_seed(k));
  k = base; k.iteration = 4; firsts.insert(derive_seed(k));
  k = base; k.direction = 3; firsts.insert(derive_seed(k));
  k = base; k.sign = 0; firsts.insert(derive_seed(k));
  k = base; k.episode = 5; firsts.insert(derive_seed(k));
  EXPECT_EQ(firsts.size(), 7u);
}

TEST(KeyedStream, UniformMomentsAndRange) {
  Stream s(Key{.run_seed = 1});
  const int n = 200000;
  double sum = 0, sq = 0;
  for (int i = 0; i < n; ++i) {
    const double u = s.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sq += u * u;
  }
  const double mean = sum / n, var = sq / n - mean * mean;
  // Standard error of the mean is sqrt(1/12/n) ~ 6.5e-4; 5 sigma.
  EXPECT_NEAR(mean, 0.5, 5 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(var, 1.0 / 12, 2e-3);
}

TEST(KeyedStream, NormalMoments) {
  Stream s(Key{.run_seed = 2});
  const int n = 200000;
  double sum = 0, sq = 0;
  for (int i = 0; i < n; ++i) {
    const double z = s.normal();
    sum += z;
    sq += z * z;
  }
  EXPECT_NEAR(sum / n, 0.0, 5 / std::sqrt(n));
  EXPECT_NEAR(sq / n, 1.0, 5 * std::sqrt(2.0 / n));
}

TEST(KeyedStream, RademacherIsBalancedPlusMinusOne) {
  Stream s(Key{.run_seed = 3});
  const int n = 100000;
  int plus = 0;
  for (int i = 0; i < n; ++i) {
    const double r = s.rademacher();
    ASSERT_TRUE(r == 1.0 || r == -1.0);
    plus += r > 0;
  }
  EXPECT_NEAR(plus, n / 2, 5 * std::sqrt(n / 4.0));
}

TEST(KeyedStream, BelowIsInRangeAndCoversIt) {
  Stream s(Key{.run_seed = 4});
  int counts[5] = {0, 0, 0, 0, 0};
  for (int i = 0; i < 50000; ++i) {
    const auto v = s.below(5);
    ASSERT_LT(v, 5u);
    ++counts[v];
  }
  for (int c : counts) EXPECT_NEAR(c, 10000, 500);
}

}  // namespace
}  // namespace spsarl::rng
