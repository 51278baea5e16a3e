// The environment registry.
#include "spsarl/env/registry.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace spsarl::env {
namespace {

using ::testing::HasSubstr;

TEST(Registry, KnowsTheFiveEnvironments) {
  EXPECT_THAT(builtin_ids(),
              ::testing::ElementsAre("Acrobot-v1", "MountainCar-v0", "MountainCarContinuous-v0",
                                     "CartPole-v1", "Pendulum-v1"));
  for (std::string_view id : builtin_ids()) EXPECT_EQ(make(id)->id(), id);
  // Without register_env, the built-ins are all there is.
  EXPECT_THAT(registered_ids(), ::testing::ElementsAreArray(builtin_ids()));
}

TEST(Registry, UnknownIdNamesItAndListsKnownOnes) {
  try {
    (void)make("Acrobot-v0");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_THAT(m, HasSubstr("'Acrobot-v0'"));
    for (std::string_view id : registered_ids()) EXPECT_THAT(m, HasSubstr(std::string(id)));
  }
}

TEST(Registry, OverridesTheTimeLimit) {
  auto env = make("Acrobot-v1", {.max_episode_steps = 2000});
  EXPECT_EQ(env->max_episode_steps(), 2000);
  env->reset(0);
  int steps = 0;
  for (;;) {
    ++steps;
    // Action 1 (no torque) never reaches the goal from the resting start.
    if (env->step(1).done()) break;
  }
  EXPECT_EQ(steps, 2000);
}

TEST(Registry, RejectsNonPositiveLimits) {
  EXPECT_THAT(
      [] { (void)make("CartPole-v1", {.max_episode_steps = 0}); },
      ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("max_episode_steps must be > 0")));
  EXPECT_THROW((void)make("Pendulum-v1", {.max_episode_steps = -5}), std::invalid_argument);
}

}  // namespace
}  // namespace spsarl::env
