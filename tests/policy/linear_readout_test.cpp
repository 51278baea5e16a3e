// The baselines' double readout y = W [h; 1] (policy/linear_readout.hpp).
#include "spsarl/policy/linear_readout.hpp"

#include <gtest/gtest.h>

#include <array>
#include <stdexcept>
#include <vector>

namespace spsarl::policy {
namespace {

std::vector<double> as_vector(std::span<const double> y) { return {y.begin(), y.end()}; }

TEST(LinearReadout, WithoutABiasIsWTimesTheState) {
  LinearReadout r((Eigen::MatrixXd(2, 2) << 1, 2, 3, 4).finished(), false);
  EXPECT_EQ(r.n_state(), 2);
  EXPECT_EQ(r.n_outputs(), 2);
  const std::array<double, 2> h{1.0, -2.0};
  EXPECT_EQ(as_vector(r.apply(h)), (std::vector<double>{-3, -5}));
}

TEST(LinearReadout, TheBiasIsTheLastColumnOnEveryCall) {
  // W = [1 2 | 10; 3 4 | 20]: y = W_h h + b.
  LinearReadout r((Eigen::MatrixXd(2, 3) << 1, 2, 10, 3, 4, 20).finished(), true);
  EXPECT_EQ(r.n_state(), 2);
  const std::array<double, 2> h{1.0, -2.0}, zero{0.0, 0.0};
  EXPECT_EQ(as_vector(r.apply(h)), (std::vector<double>{7, 15}));
  // The constant 1 of x = [h; 1] is not overwritten by the state of a later call.
  EXPECT_EQ(as_vector(r.apply(zero)), (std::vector<double>{10, 20}));
  EXPECT_EQ(as_vector(r.apply(h)), (std::vector<double>{7, 15}));
}

TEST(LinearReadout, SetWeightsKeepsTheShape) {
  LinearReadout r(Eigen::MatrixXd::Zero(2, 3), true);
  const std::array<double, 2> h{1.0, 1.0};
  EXPECT_EQ(as_vector(r.apply(h)), (std::vector<double>{0, 0}));
  r.set_weights((Eigen::MatrixXd(2, 3) << 1, 1, 1, 0, 0, -1).finished());
  EXPECT_EQ(as_vector(r.apply(h)), (std::vector<double>{3, -1}));
  EXPECT_THROW(r.set_weights(Eigen::MatrixXd::Zero(2, 2)), std::invalid_argument);
  EXPECT_THROW(r.set_weights(Eigen::MatrixXd::Zero(3, 3)), std::invalid_argument);
  EXPECT_EQ(as_vector(r.apply(h)), (std::vector<double>{3, -1}));  // a refused W changes nothing
}

TEST(LinearReadout, RefusesAReadoutWithoutStateOrOutputs) {
  EXPECT_THROW(LinearReadout(Eigen::MatrixXd::Zero(0, 3), true), std::invalid_argument);
  EXPECT_THROW(LinearReadout(Eigen::MatrixXd::Zero(2, 1), true), std::invalid_argument);
  EXPECT_THROW(LinearReadout(Eigen::MatrixXd::Zero(2, 0), false), std::invalid_argument);
  EXPECT_NO_THROW(LinearReadout(Eigen::MatrixXd::Zero(2, 1), false));
}

}  // namespace
}  // namespace spsarl::policy
