// θ_best tracking (run::BestThetaTracker): the definition (highest eval_return, ties keep the
// earliest, NaN never counts, a diverged iteration is not one), no allocation after set-up, the
// checkpoint's loan of its vector, and what it writes to the log.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <vector>

#include "spsarl/run/observers.hpp"

namespace spsarl::run {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

train::IterationStats row(std::int64_t k, double eval_return) {
  train::IterationStats s;
  s.iteration = k;
  s.eval_return = eval_return;
  return s;
}

// Feeds rows k = 0, 1, ... with these returns; θ_{k+1} is the constant k + 1.
void feed(BestThetaTracker& t, const std::vector<double>& returns, std::int64_t first = 0) {
  for (std::size_t i = 0; i < returns.size(); ++i) {
    const std::int64_t k = first + static_cast<std::int64_t>(i);
    t.on_iteration(row(k, returns[i]), k + 1,
                   Eigen::VectorXd::Constant(5, static_cast<double>(k + 1)));
  }
}

TEST(BestThetaTracker, KeepsTheEarliestHighestAndIgnoresNaN) {
  BestThetaTracker t(io::BestTheta{}, 5);
  feed(t, {kNaN});
  EXPECT_FALSE(t.best().found());
  EXPECT_EQ(t.best().next_iteration, 1);
  feed(t, {-std::numeric_limits<double>::infinity(), -3.0, -1.0, kNaN, -1.0, -2.0, -0.5, -0.5}, 1);
  const io::BestTheta& b = t.best();
  EXPECT_EQ(b.iteration, 7);  // -0.5 first at row 7; the tie at row 8 keeps it
  EXPECT_EQ(b.eval_return, -0.5);
  EXPECT_EQ(b.theta, Eigen::VectorXd::Constant(5, 8.0));  // θ_{k+1}
  EXPECT_EQ(b.first_iteration, 0);
  EXPECT_EQ(b.next_iteration, 9);
}

TEST(BestThetaTracker, MinusInfinityCountsAsAReturn) {
  BestThetaTracker t(io::BestTheta{}, 5);
  feed(t, {kNaN, -std::numeric_limits<double>::infinity(), kNaN});
  EXPECT_EQ(t.best().iteration, 1);
}

TEST(BestThetaTracker, ADivergedIterationIsNotConsidered) {
  BestThetaTracker t(io::BestTheta{}, 5);
  feed(t, {1.0, 2.0});
  // A diverged iteration reports next_iteration == its own index (and, here, a huge return).
  t.on_iteration(row(2, 100.0), 2, Eigen::VectorXd::Constant(5, 99.0));
  EXPECT_EQ(t.best().iteration, 1);
  EXPECT_EQ(t.best().next_iteration, 2);
}

TEST(BestThetaTracker, CopiesIntoTheVectorAllocatedUpFront) {
  BestThetaTracker t(io::BestTheta{}, 5);
  const double* storage = t.best().theta.data();
  ASSERT_EQ(t.best().theta.size(), 5);
  feed(t, {1.0, 2.0, 3.0, 4.0});
  EXPECT_EQ(t.best().theta.data(), storage);
  EXPECT_EQ(t.best().iteration, 3);
  // A checkpoint borrows the vector itself and gives it back.
  io::Checkpoint c;
  {
    const BestThetaTracker::Loan loan(t, c.best);
    ASSERT_TRUE(c.best.has_value());
    EXPECT_EQ(c.best->theta.data(), storage);
    EXPECT_EQ(c.best->iteration, 3);
  }
  EXPECT_FALSE(c.best.has_value());
  EXPECT_EQ(t.best().theta.data(), storage);
  feed(t, {5.0}, 4);
  EXPECT_EQ(t.best().theta.data(), storage);
  EXPECT_EQ(t.best().theta, Eigen::VectorXd::Constant(5, 5.0));
}

// With observation normalisation, each new θ_best takes a copy of the statistics in force when
// its row is reported, and keeps it while later rows (and statistics) come and go.
TEST(BestThetaTracker, KeepsTheStatisticsOfItsOwnIteration) {
  env::ObservationStats live(2);
  const std::vector<int> kept{0, 1};
  BestThetaTracker t(io::BestTheta{}, 5, &live);
  auto observe = [&](double x) { live.push(std::vector<double>{x, -x}, kept); };
  observe(1.0);
  observe(3.0);
  feed(t, {1.0});
  const std::vector<double> at_best = live.to_vector();
  ASSERT_EQ(t.best().observation_stats.size(), static_cast<Eigen::Index>(at_best.size()));
  observe(10.0);
  feed(t, {0.5, kNaN}, 1);  // not better: the statistics stay the first row's
  EXPECT_EQ(std::vector<double>(t.best().observation_stats.begin(), t.best().observation_stats.end()), at_best);
  feed(t, {2.0}, 3);
  EXPECT_EQ(t.best().iteration, 3);
  EXPECT_EQ(std::vector<double>(t.best().observation_stats.begin(), t.best().observation_stats.end()),
            live.to_vector());
  // Without normalisation there are none.
  BestThetaTracker plain(io::BestTheta{}, 5);
  feed(plain, {1.0});
  EXPECT_EQ(plain.best().observation_stats.size(), 0);
}

TEST(BestThetaTracker, ContinuesFromACheckpointsState) {
  // Uninterrupted, and resumed after row 3 from the state a checkpoint saved: the same θ_best.
  const std::vector<double> returns{-5.0, -2.0, -4.0, -2.0, -1.5, -3.0, -1.5};
  BestThetaTracker whole(io::BestTheta{}, 5);
  feed(whole, returns);
  BestThetaTracker first(io::BestTheta{}, 5);
  feed(first, {returns.begin(), returns.begin() + 4});
  BestThetaTracker resumed(first.best(), 5);
  feed(resumed, {returns.begin() + 4, returns.end()}, 4);
  EXPECT_EQ(resumed.best().iteration, whole.best().iteration);
  EXPECT_EQ(resumed.best().eval_return, whole.best().eval_return);
  EXPECT_EQ(resumed.best().theta, whole.best().theta);
  EXPECT_EQ(resumed.best().next_iteration, whole.best().next_iteration);
  // A saved state of another size does not fit.
  EXPECT_THROW(BestThetaTracker(whole.best(), 6), std::invalid_argument);
}

TEST(BestThetaTracker, WritesToTheLogOnlyWhatChanged) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("spsarl-best-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  io::RunInfo info;
  info.name = "x-all-seed1";
  info.theta_initial = Eigen::VectorXd::Zero(5);
  {
    io::RunLog log = io::RunLog::open(dir / "r.h5", info, io::OpenMode::kCreate);
    BestThetaTracker t(io::BestTheta{}, 5);
    t.write(log);
    feed(t, {1.0, 3.0, 2.0});
    t.write(log);
    log.close();
  }
  const io::RunContents c = io::read_run(dir / "r.h5");
  ASSERT_TRUE(c.theta_best.has_value());
  EXPECT_EQ(c.theta_best->iteration, 1);
  EXPECT_EQ(c.theta_best->eval_return, 3.0);
  EXPECT_EQ(c.theta_best->next_iteration, 3);
  EXPECT_EQ(c.theta_best->theta, Eigen::VectorXd::Constant(5, 2.0));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace spsarl::run
