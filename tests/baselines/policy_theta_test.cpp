// Every method's θ mapped onto the policy that acts with it (baselines/policy_theta.hpp).
#include "spsarl/baselines/policy_theta.hpp"

#include <gtest/gtest.h>

#include <array>
#include <span>
#include <stdexcept>
#include <vector>

namespace spsarl::baselines {
namespace {

// W_s 2×1, W_h 2×2, then the readout blocks over n_h = 2 features (b_ blocks: one column).
optim::BlockLayout layout(std::initializer_list<std::pair<const char*, Eigen::Index>> readouts) {
  optim::BlockLayout l{{"W_s", 0, 2, 1}, {"W_h", 2, 2, 2}};
  Eigen::Index offset = 6;
  for (const auto& [name, rows] : readouts) {
    const Eigen::Index cols = name[0] == 'b' ? 1 : 2;
    l.push_back({name, offset, rows, cols});
    offset += rows * cols;
  }
  return l;
}

Eigen::VectorXd iota(Eigen::Index n) {
  return Eigen::VectorXd::LinSpaced(n, 0, static_cast<double>(n - 1));
}

TEST(ActingPolicy, SpsaIsItsOwnPolicyWithTheEsnReadout) {
  const optim::BlockLayout esn = layout({{"W_a", 3}});
  const ActingPolicy p = acting_policy(esn, iota(12), esn);
  EXPECT_EQ(p.esn_theta, iota(12));
  EXPECT_FALSE(p.readout.has_value());  // SPSA keeps the ESN's float readout: bits as before
}

TEST(ActingPolicy, QActsWithItsDoubleReadoutWithAndWithoutTheBias) {
  const optim::BlockLayout esn = layout({{"W_a", 3}});
  const ActingPolicy plain = acting_policy(layout({{"W_q", 3}}), iota(12), esn);
  EXPECT_EQ(plain.esn_theta, iota(12));
  ASSERT_TRUE(plain.readout.has_value());
  EXPECT_FALSE(plain.readout->bias());
  EXPECT_EQ(plain.readout->weights(), Eigen::Map<const Eigen::MatrixXd>(iota(12).data() + 6, 3, 2));
  // W_q = [6 9; 7 10; 8 11], b_q = (12, 13, 14): the readout is [W_q | b_q].
  ActingPolicy biased = acting_policy(layout({{"W_q", 3}, {"b_q", 3}}), iota(15), esn);
  EXPECT_EQ(biased.esn_theta, iota(12));
  ASSERT_TRUE(biased.readout.has_value());
  EXPECT_TRUE(biased.readout->bias());
  EXPECT_EQ(biased.readout->weights(),
            (Eigen::MatrixXd(3, 3) << 6, 9, 12, 7, 10, 13, 8, 11, 14).finished());
  // y = W_q h + b_q.
  const std::array<double, 2> h{1.0, -1.0};
  const std::span<const double> y = biased.readout->apply(h);
  EXPECT_EQ(std::vector<double>(y.begin(), y.end()), (std::vector<double>{9, 10, 11}));
}

TEST(ActingPolicy, ActorCriticDropsTheCriticAndStacksTheGaussianReadouts) {
  const optim::BlockLayout esn = layout({{"W_a", 2}});  // 1 action dimension: mean row, sd row
  const optim::BlockLayout gauss = layout({{"W_mu", 1}, {"W_sd", 1}, {"W_v", 1}});
  const Eigen::VectorXd theta = iota(12);  // W_mu = [6 7], W_sd = [8 9], W_v = [10 11]
  ActingPolicy p = acting_policy(gauss, theta, esn);
  ASSERT_EQ(p.esn_theta.size(), 10);
  EXPECT_EQ(p.esn_theta.head(6), theta.head(6));
  // W_a = [W_mu; W_sd] column-major: (6, 8), (7, 9).
  EXPECT_EQ(p.esn_theta.tail(4), (Eigen::VectorXd(4) << 6, 8, 7, 9).finished());
  EXPECT_EQ(p.readout->weights(), (Eigen::MatrixXd(2, 2) << 6, 7, 8, 9).finished());
  // With the bias: W_mu = [6 7], b_mu = 8, W_sd = [9 10], b_sd = 11, W_v = [12 13], b_v = 14.
  const optim::BlockLayout gauss_b =
      layout({{"W_mu", 1}, {"b_mu", 1}, {"W_sd", 1}, {"b_sd", 1}, {"W_v", 1}, {"b_v", 1}});
  p = acting_policy(gauss_b, iota(15), esn);
  EXPECT_EQ(p.esn_theta.tail(4), (Eigen::VectorXd(4) << 6, 9, 7, 10).finished());
  EXPECT_EQ(p.readout->weights(), (Eigen::MatrixXd(2, 3) << 6, 7, 8, 9, 10, 11).finished());
  const optim::BlockLayout soft = layout({{"W_logits", 2}, {"W_v", 1}});
  p = acting_policy(soft, theta, esn);
  EXPECT_EQ(p.esn_theta, theta.head(10));
  EXPECT_FALSE(p.readout->bias());
  const optim::BlockLayout soft_b =
      layout({{"W_logits", 2}, {"b_logits", 2}, {"W_v", 1}, {"b_v", 1}});
  p = acting_policy(soft_b, iota(15), esn);
  EXPECT_EQ(p.readout->weights(), (Eigen::MatrixXd(2, 3) << 6, 8, 10, 7, 9, 11).finished());
}

TEST(ActingPolicy, RefusesUnknownLayoutsAndShapes) {
  const optim::BlockLayout esn = layout({{"W_a", 3}});
  EXPECT_THROW((void)acting_policy(layout({{"W_x", 3}}), iota(12), esn), std::invalid_argument);
  EXPECT_THROW((void)acting_policy(layout({{"W_a", 2}}), iota(10), esn), std::invalid_argument);
  EXPECT_THROW((void)acting_policy(layout({{"W_a", 3}}), iota(11), esn), std::invalid_argument);
  // SPSA has no bias; a baseline's biases are all there or none.
  EXPECT_THROW((void)acting_policy(layout({{"W_a", 3}, {"b_a", 3}}), iota(15), esn),
               std::invalid_argument);
  const optim::BlockLayout esn2 = layout({{"W_a", 2}});
  EXPECT_THROW(
      (void)acting_policy(layout({{"W_logits", 2}, {"b_logits", 2}, {"W_v", 1}}), iota(12), esn2),
      std::invalid_argument);
  EXPECT_THROW((void)acting_policy(layout({{"W_q", 3}, {"b_x", 3}}), iota(15), esn),
               std::invalid_argument);
}

}  // namespace
}  // namespace spsarl::baselines
