// Acrobot steps from any set_state, however far out its angles (tests/fuzz/fuzz_gym_csv found
// `spsarl gym-check` hanging in Python's wrap loop on a CSV state of 1e300).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>

#include "spsarl/env/registry.hpp"

namespace spsarl::env {
namespace {

TEST(AcrobotWrap, HugeAndInfiniteAnglesStepInBoundedTime) {
  auto env = make("Acrobot-v1");
  for (const double angle : {1e300, -1e300, 1e17, std::numeric_limits<double>::infinity()}) {
    const std::array<double, 4> s = {angle, -angle, 0.0, 0.0};
    env->set_state(s, 0);
    env->step(1);
    const double theta1 = env->state()[0];
    EXPECT_TRUE(std::isnan(theta1) || std::fabs(theta1) <= M_PI) << angle;
  }
}

TEST(AcrobotWrap, ModerateAnglesStillWrapByPythonsLoop) {
  // 500 turns out is below the fmod threshold: the result is the loop's, as in acrobot.py.
  auto env = make("Acrobot-v1");
  const std::array<double, 4> s = {1000.0 * M_PI + 0.5, 0.25, 0.0, 0.0};
  env->set_state(s, 0);
  env->step(1);
  EXPECT_LE(std::fabs(env->state()[0]), M_PI);
}

}  // namespace
}  // namespace spsarl::env
