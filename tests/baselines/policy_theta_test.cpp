// Every method's θ mapped onto the ESN θ its policy acts with (baselines/policy_theta.hpp).
#include "spsarl/baselines/policy_theta.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace spsarl::baselines {
namespace {

// W_s 2×1, W_h 2×2, then the readout blocks over n_h = 2 features.
optim::BlockLayout layout(std::initializer_list<std::pair<const char*, Eigen::Index>> readouts) {
  optim::BlockLayout l{{"W_s", 0, 2, 1}, {"W_h", 2, 2, 2}};
  Eigen::Index offset = 6;
  for (const auto& [name, rows] : readouts) {
    l.push_back({name, offset, rows, 2});
    offset += rows * 2;
  }
  return l;
}

Eigen::VectorXd iota(Eigen::Index n) { return Eigen::VectorXd::LinSpaced(n, 0, static_cast<double>(n - 1)); }

TEST(EsnPolicyTheta, SpsaAndQAreTheirOwnPolicy) {
  const optim::BlockLayout esn = layout({{"W_a", 3}});
  for (const char* readout : {"W_a", "W_q"}) {
    const optim::BlockLayout l = layout({{readout, 3}});
    Eigen::VectorXd out;
    esn_policy_theta(l, iota(12), esn, out);
    EXPECT_EQ(out, iota(12));
  }
}

TEST(EsnPolicyTheta, ActorCriticDropsTheCriticAndStacksTheGaussianReadouts) {
  const optim::BlockLayout esn = layout({{"W_a", 2}});  // 1 action dimension: mean row, sd row
  const optim::BlockLayout gauss = layout({{"W_mu", 1}, {"W_sd", 1}, {"W_v", 1}});
  const Eigen::VectorXd theta = iota(12);  // W_mu = [6 7], W_sd = [8 9], W_v = [10 11]
  Eigen::VectorXd out;
  esn_policy_theta(gauss, theta, esn, out);
  ASSERT_EQ(out.size(), 10);
  EXPECT_EQ(out.head(6), theta.head(6));
  // W_a = [W_mu; W_sd] column-major: (6, 8), (7, 9).
  EXPECT_EQ(out.tail(4), (Eigen::VectorXd(4) << 6, 8, 7, 9).finished());
  const optim::BlockLayout soft = layout({{"W_logits", 2}, {"W_v", 1}});
  esn_policy_theta(soft, theta, esn, out);
  EXPECT_EQ(out, theta.head(10));
}

TEST(EsnPolicyTheta, RefusesUnknownLayoutsAndShapes) {
  const optim::BlockLayout esn = layout({{"W_a", 3}});
  Eigen::VectorXd out;
  EXPECT_THROW(esn_policy_theta(layout({{"W_x", 3}}), iota(12), esn, out), std::invalid_argument);
  EXPECT_THROW(esn_policy_theta(layout({{"W_a", 2}}), iota(10), esn, out), std::invalid_argument);
  EXPECT_THROW(esn_policy_theta(layout({{"W_a", 3}}), iota(11), esn, out), std::invalid_argument);
}

}  // namespace
}  // namespace spsarl::baselines
