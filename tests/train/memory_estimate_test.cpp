// The up-front memory estimate: it grows with dim θ as measured (scale.sh) and the refusal
// names the sizes and the key to change.
#include "spsarl/train/memory_estimate.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace spsarl::train {
namespace {

config::Config with_units(int n) {
  return config::parse_config("[env]\nid = \"MountainCar-v0\"\n[policy]\nreservoir_size = " + std::to_string(n) + "\n",
                              "test.toml");
}

TEST(MemoryEstimate, GrowsWithThetaAndCoversTheMeasuredPeak) {
  const MemoryEstimate small = estimate_memory(with_units(40));
  const MemoryEstimate big = estimate_memory(with_units(5000));
  EXPECT_LT(small.total(), std::size_t{64} << 20);
  // scale.sh measured a peak RSS of 1095 MiB for a dense n = 5000 (d = 25M) in one process, since
  // the initialisation draws W_h straight into θ and checkpoints stream (2381 MiB before).
  EXPECT_GT(big.total(), std::size_t{1095} << 20);
  EXPECT_LT(big.total(), std::size_t{4} << 30);
  EXPECT_GT(big.theta_vectors, 5 * 25'000'000 * sizeof(double) - 1);
  // The root's θ_best: one more θ, counted in the total.
  EXPECT_EQ(5 * big.theta_best, big.theta_vectors);  // θ_vectors: 5 θ-sized vectors
  EXPECT_EQ(5 * small.theta_best, small.theta_vectors);
  EXPECT_EQ(big.total(), big.theta_vectors + big.theta_best + big.esn + big.spsa +
                             big.init_transient + big.checkpoint + big.baseline);
  EXPECT_NE(big.describe().find("θ_best 0.19"), std::string::npos) << big.describe();
}

TEST(MemoryEstimate, RefusesWithAClearMessage) {
  EXPECT_NO_THROW(check_memory_fits(with_units(5000), 0));  // unknown: no check
  EXPECT_NO_THROW(check_memory_fits(with_units(40), std::size_t{1} << 30));
  try {
    check_memory_fits(with_units(5000), std::size_t{1} << 30);
    FAIL() << "expected a refusal";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("GiB"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("policy.reservoir_size (5000)"));
  }
}

}  // namespace
}  // namespace spsarl::train
