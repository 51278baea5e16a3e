// The up-front memory estimate: it grows with dim θ as measured (scale.sh) and the refusal
// names the sizes and the key to change.
#include "spsarl/train/memory_estimate.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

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
                             big.init_transient + big.checkpoint + big.per_item + big.baseline);
  EXPECT_NE(big.describe().find("θ_best 0.19"), std::string::npos) << big.describe();
}

// Every per-item buffer of an iteration is counted: 10^9 directions (2·10^9 work items, tens of GB)
// must be refused up front, not found by the OOM killer.
TEST(MemoryEstimate, CountsEveryWorkItem) {
  auto with_directions = [](long long n) {
    return config::parse_config("[env]\nid = \"MountainCar-v0\"\n[policy]\nreservoir_size = 40\n[spsa]\ndirections = " +
                                    std::to_string(n) + "\n",
                                "test.toml");
  };
  const MemoryEstimate one = estimate_memory(with_directions(1));
  const MemoryEstimate huge = estimate_memory(with_directions(1'000'000'000));
  EXPECT_LT(one.per_item, std::size_t{1} << 10);
  // 2·10^9 items of a WorkItem and an EpisodeOutcome each (40 bytes) at the least.
  EXPECT_GT(huge.per_item, std::size_t{80'000'000'000});
  EXPECT_EQ(huge.total() - one.total(), huge.per_item - one.per_item);
  try {
    check_memory_fits(with_directions(1'000'000'000), std::size_t{16} << 30);
    ADD_FAILURE() << "10^9 directions fit in 16 GiB";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("work items"));
    EXPECT_THAT(e.what(), testing::HasSubstr("spsa.directions (1000000000)"));
  }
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

// P ranks on one host all check MemAvailable before any has allocated: the check counts them all
// (one root with θ_best and the checkpoint buffer, P − 1 workers without).
TEST(MemoryEstimate, CountsEveryRankOnTheHost) {
  const config::Config c = with_units(2000);
  const MemoryEstimate m = estimate_memory(c);
  EXPECT_EQ(m.host_total(1), m.total());
  EXPECT_EQ(m.host_total(3), m.total() + 2 * (m.total() - m.theta_best - m.checkpoint));
  const std::size_t room = m.host_total(2) - 1;  // one rank fits, two do not
  EXPECT_NO_THROW(check_memory_fits(c, room, 1));
  try {
    check_memory_fits(c, room, 2);
    FAIL() << "expected a refusal";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("for the 2 ranks on this host"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("run fewer ranks per host"));
  }
}

TEST(MemoryEstimate, ReadsTheRanksOnThisHostFromTheLauncher) {
  const char* names[] = {"OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS", "SLURM_NTASKS_PER_NODE"};
  std::vector<std::pair<std::string, std::string>> saved;
  for (const char* n : names) {
    if (const char* v = std::getenv(n)) saved.emplace_back(n, v);
    ::unsetenv(n);
  }
  EXPECT_EQ(ranks_on_this_host(), 1);
  // A batch script's task count reaches a serial run inside it too: not a count of ranks.
  ::setenv("SLURM_NTASKS_PER_NODE", "32", 1);
  EXPECT_EQ(ranks_on_this_host(), 1);
  ::setenv("MPI_LOCALNRANKS", "4", 1);
  EXPECT_EQ(ranks_on_this_host(), 4);
  ::setenv("OMPI_COMM_WORLD_LOCAL_SIZE", "3", 1);  // OpenMPI's own figure comes first
  EXPECT_EQ(ranks_on_this_host(), 3);
  ::setenv("OMPI_COMM_WORLD_LOCAL_SIZE", "3(x2)", 1);  // not a count: the next one is used
  EXPECT_EQ(ranks_on_this_host(), 4);
  for (const char* n : names) ::unsetenv(n);
  for (const auto& [n, v] : saved) ::setenv(n.c_str(), v.c_str(), 1);
}

}  // namespace
}  // namespace spsarl::train

namespace spsarl::train {
namespace {

// Every policy type is estimated from its own layout, and the refusal names its own size key.
TEST(MemoryEstimate, CoversEveryPolicyType) {
  auto gru = [](int h) {
    return config::parse_config("[env]\nid = \"MountainCar-v0\"\n[policy]\ntype = \"gru\"\nhidden_size = " +
                                    std::to_string(h) + "\n",
                                "test");
  };
  const MemoryEstimate small = estimate_memory(gru(32)), big = estimate_memory(gru(20000));
  EXPECT_GT(big.esn, 300 * small.esn);  // θ grows with h²: 3h² floats
  EXPECT_GE(big.theta_vectors, 8u * 3u * 20000u * 20000u);
  try {
    check_memory_fits(gru(20000), std::size_t{1} << 30);
    ADD_FAILURE() << "a 20000-unit GRU fits in 1 GiB?";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("lower policy.hidden_size (20000)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace spsarl::train
