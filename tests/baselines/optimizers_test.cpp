// RMSProp and Adam against steps computed by hand (PyTorch's formulas).
#include <gtest/gtest.h>

#include <cmath>

#include "spsarl/optim/adam.hpp"
#include "spsarl/optim/rmsprop.hpp"

namespace spsarl::optim {
namespace {

TEST(RmsProp, TwoStepsByHand) {
  RmsProp opt({.learning_rate = 0.1, .decay = 0.9, .epsilon = 1e-8}, 2);
  Eigen::VectorXd theta(2), g(2);
  theta << 1.0, -2.0;
  g << 0.5, -4.0;
  opt.step(theta, g);
  // v = 0.1 g² = (0.025, 1.6); θ −= 0.1 g / (√v + ε)
  const double v0 = 0.025, v1 = 1.6;
  EXPECT_NEAR(opt.square_average()[0], v0, 1e-15);
  EXPECT_NEAR(opt.square_average()[1], v1, 1e-15);
  const double t0 = 1.0 - 0.1 * 0.5 / (std::sqrt(v0) + 1e-8);
  const double t1 = -2.0 + 0.1 * 4.0 / (std::sqrt(v1) + 1e-8);
  EXPECT_NEAR(theta[0], t0, 1e-14);
  EXPECT_NEAR(theta[1], t1, 1e-14);
  g << -1.0, 0.0;
  opt.step(theta, g);
  const double w0 = 0.9 * v0 + 0.1 * 1.0, w1 = 0.9 * v1;
  EXPECT_NEAR(theta[0], t0 + 0.1 / (std::sqrt(w0) + 1e-8), 1e-14);
  EXPECT_NEAR(theta[1], t1, 1e-15);  // zero gradient: no move
  EXPECT_NEAR(opt.square_average()[1], w1, 1e-15);
}

TEST(Adam, TwoStepsByHand) {
  Adam opt({.learning_rate = 0.01, .beta1 = 0.9, .beta2 = 0.999, .epsilon = 1e-8}, 1);
  Eigen::VectorXd theta = Eigen::VectorXd::Constant(1, 0.5), g = Eigen::VectorXd::Constant(1, 2.0);
  opt.step(theta, g);
  // Step 1: m̂ = g, v̂ = g²: the step is lr · sign(g) (up to ε).
  EXPECT_NEAR(theta[0], 0.5 - 0.01 * 2.0 / (2.0 + 1e-8), 1e-15);
  EXPECT_EQ(opt.step_count(), 1);
  const double after1 = theta[0];
  g[0] = -1.0;
  opt.step(theta, g);
  const double m = 0.9 * 0.2 + 0.1 * -1.0;          // 0.08
  const double v = 0.999 * 0.004 + 0.001 * 1.0;     // 0.004996
  const double mh = m / (1 - 0.81), vh = v / (1 - 0.999 * 0.999);
  EXPECT_NEAR(opt.first_moment()[0], m, 1e-15);
  EXPECT_NEAR(opt.second_moment()[0], v, 1e-15);
  EXPECT_NEAR(theta[0], after1 - 0.01 * mh / (std::sqrt(vh) + 1e-8), 1e-14);
}

TEST(Adam, RestoreContinuesIdentically) {
  Adam a({.learning_rate = 0.05}, 3), b({.learning_rate = 0.05}, 3);
  Eigen::VectorXd ta = Eigen::VectorXd::LinSpaced(3, -1, 1), g(3);
  for (int i = 0; i < 5; ++i) {
    g << std::sin(i), std::cos(i), 0.3 * i;
    a.step(ta, g);
  }
  Eigen::VectorXd tb = ta;
  b.restore(a.first_moment(), a.second_moment(), a.step_count());
  g << 0.7, -0.2, 1.1;
  a.step(ta, g);
  b.step(tb, g);
  EXPECT_EQ(ta, tb);
  EXPECT_THROW(b.restore(Eigen::VectorXd(2), Eigen::VectorXd(3), 1), std::invalid_argument);
  EXPECT_THROW(RmsProp({.learning_rate = -1.0}, 2), std::invalid_argument);
}

}  // namespace
}  // namespace spsarl::optim
