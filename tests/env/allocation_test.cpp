// step, reset and ObservationFilter::apply must not allocate: counted by the replacement
// operator new of tests/support/counting_new.cpp.
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "../support/counting_new.hpp"
#include "spsarl/env/acrobot.hpp"
#include "spsarl/env/cartpole.hpp"
#include "spsarl/env/mountain_car.hpp"
#include "spsarl/env/mountain_car_continuous.hpp"
#include "spsarl/env/observation_filter.hpp"
#include "spsarl/env/pendulum.hpp"
#include "spsarl/env/registry.hpp"

namespace spsarl::env {
namespace {

TEST(Allocation, StepResetAndFilterAllocateNothing) {
  for (std::string_view id : builtin_ids()) {
    SCOPED_TRACE(std::string(id));
    auto env = make(id);  // allocates, before counting
    const ObservationFilter filter(*env, ObservationMode::kPositions);
    std::vector<double> out(static_cast<std::size_t>(filter.output_dim()));
    const long before = spsarl::testing::allocation_count();
    std::uint64_t seed = 0;
    env->reset(seed);
    for (int i = 0; i < 3000; ++i) {
      StepResult r;
      if (env->action_type() == ActionType::kDiscrete) {
        r = env->step(i % env->num_actions());
      } else {
        const std::array<double, 1> a = {(i % 5) * 0.5 - 1.0};
        r = env->step(a);
      }
      filter.apply(env->observation(), out);
      if (r.done()) env->reset(++seed);
    }
    EXPECT_EQ(spsarl::testing::allocation_count() - before, 0);
  }
}

TEST(Allocation, CounterWorks) {
  const long before = spsarl::testing::allocation_count();
  auto env = make("CartPole-v1");
  EXPECT_GT(spsarl::testing::allocation_count() - before, 0);
}

}  // namespace
}  // namespace spsarl::env
