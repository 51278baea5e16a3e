// The pure logic of the dynamic schedule: tickets to items over many batches and ranks, and the
// outcome words that a bitwise-OR reduction must carry bit for bit.
#include "dist/item_schedule.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "spsarl/dist/mpi_evaluator.hpp"

namespace spsarl::dist {
namespace {

// P ranks drawing from one shared counter in a random interleaving, batch after batch, as
// ItemDispenser lets them: returns, per batch, which rank ran each item (-1: nobody).
struct Simulation {
  int ranks;
  std::int64_t counter = 0;
  std::vector<TicketBook> books;
  std::mt19937_64 rng{12345};

  explicit Simulation(int p) : ranks(p) {
    for (int r = 0; r < p; ++r) books.emplace_back(p, r);
  }

  std::vector<int> batch(std::size_t n) {
    std::vector<int> runner(n, -1);
    std::vector<int> active;
    for (int r = 0; r < ranks; ++r) {
      TicketBook& b = books[static_cast<std::size_t>(r)];
      b.begin(n);
      if (const auto first = b.first_item()) {
        EXPECT_EQ(runner[*first], -1) << "item " << *first << " pre-assigned twice";
        runner[*first] = r;
      }
      if (b.draws()) active.push_back(r);
    }
    std::vector<int> overshoots(static_cast<std::size_t>(ranks), 0);
    while (!active.empty()) {  // a random free rank draws next
      const std::size_t pick = rng() % active.size();
      const int r = active[pick];
      const auto item = books[static_cast<std::size_t>(r)].item_of(counter++);
      if (!item) {
        ++overshoots[static_cast<std::size_t>(r)];
        active.erase(active.begin() + static_cast<std::ptrdiff_t>(pick));
        continue;
      }
      EXPECT_EQ(runner[*item], -1) << "item " << *item << " handed out twice";
      runner[*item] = r;
    }
    const bool drew = n > static_cast<std::size_t>(ranks);
    for (int r = 0; r < ranks; ++r) {
      EXPECT_EQ(overshoots[static_cast<std::size_t>(r)], drew ? 1 : 0) << "rank " << r;
      const std::int64_t used = books[static_cast<std::size_t>(r)].end();
      EXPECT_EQ(used, drew ? static_cast<std::int64_t>(n) : 0);
      // Every rank's base of the next batch is the counter as the batch left it.
      EXPECT_EQ(books[static_cast<std::size_t>(r)].base(), counter) << "rank " << r;
    }
    return runner;
  }
};

TEST(TicketBook, EveryItemRunsExactlyOnceInEveryBatchForAnyRankCount) {
  for (const int p : {1, 2, 3, 5, 16}) {
    Simulation sim(p);
    for (const std::size_t n : {33u, 1u, 0u, 2u, 3u, 16u, 17u, 65u, 5u, 100u}) {
      const std::vector<int> runner = sim.batch(n);
      for (std::size_t i = 0; i < n; ++i) EXPECT_GE(runner[i], 0) << "P=" << p << " n=" << n << " item " << i;
    }
  }
}

TEST(TicketBook, FirstItemsArePreassignedAndNeedNoTicket) {
  TicketBook b(4, 2);
  b.begin(3);
  EXPECT_EQ(b.first_item(), std::optional<std::size_t>(2));
  EXPECT_FALSE(b.draws());  // 3 items, 4 ranks: nobody draws, the counter does not move
  EXPECT_EQ(b.end(), 0);
  b.begin(2);
  EXPECT_EQ(b.first_item(), std::nullopt);
  b.end();
  b.begin(10);
  EXPECT_TRUE(b.draws());
  EXPECT_EQ(b.item_of(0),
            std::optional<std::size_t>(4));  // tickets start after the 4 pre-assigned items
  EXPECT_EQ(b.item_of(5), std::optional<std::size_t>(9));
  EXPECT_EQ(b.item_of(6), std::nullopt);
  EXPECT_EQ(b.end(), 10);
  b.begin(6);
  EXPECT_EQ(b.item_of(10), std::optional<std::size_t>(4));
  EXPECT_THROW((void)b.item_of(9), std::logic_error);  // a ticket of the previous batch
}

TEST(TicketBook, RefusesABadRank) {
  EXPECT_THROW(TicketBook(0, 0), std::invalid_argument);
  EXPECT_THROW(TicketBook(2, 2), std::invalid_argument);
  EXPECT_THROW(TicketBook(2, -1), std::invalid_argument);
}

bool same_bits(const train::EpisodeOutcome& a, const train::EpisodeOutcome& b) {
  return std::bit_cast<std::uint64_t>(a.total_reward) == std::bit_cast<std::uint64_t>(b.total_reward) &&
         a.steps == b.steps;
}

TEST(OutcomeWords, TheOrOfDisjointWritersCarriesEveryBitPattern) {
  const std::vector<train::EpisodeOutcome> want{
      {-0.0, 1},
      {0.0, 0},
      {std::numeric_limits<double>::quiet_NaN(), 500},
      {-std::numeric_limits<double>::infinity(), 2},
      {std::numeric_limits<double>::denorm_min(), 7},
      {-123.456, std::numeric_limits<std::int64_t>::max()},
      {std::bit_cast<double>(std::uint64_t{0xfff8'0000'dead'beefULL}), 3},  // a NaN with a payload
  };
  const std::size_t n = want.size(), p = 3;
  std::vector<std::uint64_t> reduced(exchange_words(n, p), 0);
  for (std::size_t r = 0; r < p; ++r) {  // rank r wrote items r, r+3, ... and its own step slot
    std::vector<std::uint64_t> words(exchange_words(n, p), 0);
    for (std::size_t i = r; i < n; i += p) put_outcome(words, i, want[i]);
    words[2 * n + r] = 100 + r;
    for (std::size_t w = 0; w < words.size(); ++w) reduced[w] |= words[w];
  }
  std::vector<train::EpisodeOutcome> got(n);
  take_outcomes(reduced, got);
  for (std::size_t i = 0; i < n; ++i) EXPECT_TRUE(same_bits(got[i], want[i])) << "item " << i;
  for (std::size_t r = 0; r < p; ++r) EXPECT_EQ(reduced[2 * n + r], 100 + r);
}

TEST(OutcomeWords, AnItemNoRankRanIsAnErrorNotAZeroOutcome) {
  std::vector<std::uint64_t> words(exchange_words(3, 2), 0);
  put_outcome(words, 0, {1.0, 10});
  put_outcome(words, 2, {0.0, 0});  // a real outcome of zeros still counts as run
  std::vector<train::EpisodeOutcome> out(3);
  try {
    take_outcomes(words, out);
    FAIL() << "a missing item passed";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "dynamic schedule: no rank ran item 1 of 3");
  }
  EXPECT_THROW(put_outcome(words, 1, {1.0, -1}), std::logic_error);
  EXPECT_THROW(take_outcomes(std::span<const std::uint64_t>(words).first(5), out), std::logic_error);
}

TEST(BalanceStats, MakespansOfStaticGreedyMeasuredAndIdeal) {
  BalanceStats b;
  const std::vector<train::EpisodeOutcome> out{{0, 5}, {0, 1}, {0, 1}, {0, 1}};
  const std::vector<double> ran{5, 3};  // rank 0 ran item 0, rank 1 the rest
  b.add(out, ran);
  EXPECT_EQ(b.batches, 1);
  EXPECT_DOUBLE_EQ(b.static_makespan, 6.0);  // items 0 and 2 on rank 0
  EXPECT_DOUBLE_EQ(b.greedy_makespan, 5.0);
  EXPECT_DOUBLE_EQ(b.measured_makespan, 5.0);
  EXPECT_DOUBLE_EQ(b.ideal_makespan, 4.0);
  EXPECT_DOUBLE_EQ(b.static_imbalance(), 1.5);
  EXPECT_DOUBLE_EQ(b.measured_imbalance(), 1.25);
  b.add(out, std::vector<double>{2, 6});  // a second batch adds up
  EXPECT_DOUBLE_EQ(b.measured_makespan, 11.0);
  EXPECT_DOUBLE_EQ(b.ideal_makespan, 8.0);
}

}  // namespace
}  // namespace spsarl::dist
