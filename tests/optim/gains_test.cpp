// SPSA gain sequences: l_k = l/(L+k+1)^alpha, c_k = c/(k+1)^gamma with k from 0
// (experiments/METHOD.md#gain-sequences).
#include "spsarl/optim/gains.hpp"

#include <gtest/gtest.h>

namespace spsarl::optim {
namespace {

TEST(SpsaGains, FormulasAtZeroOneTen) {
  const SpsaGains g{.l = 0.5, .c = 0.2, .L = 10.0, .alpha = 0.602, .gamma = 0.101};
  // Reference values computed independently (Python float arithmetic).
  EXPECT_NEAR(g.l_k(0), 0.11804609032737053, 1e-15);
  EXPECT_NEAR(g.l_k(1), 0.11202188962173731, 1e-15);
  EXPECT_NEAR(g.l_k(10), 0.07998231845337454, 1e-15);
  EXPECT_DOUBLE_EQ(g.c_k(0), 0.2);  // k = 0 is not a division by zero (the paper's c / k^gamma is)
  EXPECT_NEAR(g.c_k(1), 0.1864772972873665, 1e-15);
  EXPECT_NEAR(g.c_k(10), 0.15698181082132542, 1e-15);
}

TEST(SpsaGains, DefaultsAreSpallsDecayRates) {
  const SpsaGains g{.l = 1.0, .c = 1.0, .L = 0.0};
  EXPECT_EQ(g.alpha, 0.602);
  EXPECT_EQ(g.gamma, 0.101);
  EXPECT_EQ(g.alpha, kSpallAlpha);
  EXPECT_EQ(g.gamma, kSpallGamma);
  EXPECT_DOUBLE_EQ(spall_stability_constant(1000), 100.0);
}

TEST(SpsaGains, ZeroRatesGiveConstantGains) {
  const SpsaGains g{.l = 0.3, .c = 0.7, .L = 5.0, .alpha = 0.0, .gamma = 0.0};
  for (std::int64_t k : {0, 1, 10, 1000}) {
    EXPECT_EQ(g.l_k(k), 0.3);
    EXPECT_EQ(g.c_k(k), 0.7);
  }
}

TEST(SpsaGains, Decreasing) {
  const SpsaGains g{.l = 5e-3, .c = 0.1, .L = 100.0};
  for (std::int64_t k = 0; k < 50; ++k) {
    EXPECT_LT(g.l_k(k + 1), g.l_k(k));
    EXPECT_LT(g.c_k(k + 1), g.c_k(k));
  }
}

}  // namespace
}  // namespace spsarl::optim
