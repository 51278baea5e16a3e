// step, reset and ObservationFilter::apply must not allocate: counted by replacing the global
// operator new for this test executable.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "spsarl/env/acrobot.hpp"
#include "spsarl/env/cartpole.hpp"
#include "spsarl/env/mountain_car.hpp"
#include "spsarl/env/mountain_car_continuous.hpp"
#include "spsarl/env/observation_filter.hpp"
#include "spsarl/env/pendulum.hpp"
#include "spsarl/env/registry.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace spsarl::env {
namespace {

TEST(Allocation, StepResetAndFilterAllocateNothing) {
  for (std::string_view id : builtin_ids()) {
    SCOPED_TRACE(std::string(id));
    auto env = make(id);  // allocates, before counting
    const ObservationFilter filter(*env, ObservationMode::kPositions);
    std::vector<double> out(static_cast<std::size_t>(filter.output_dim()));
    const long before = g_allocations.load();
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
    EXPECT_EQ(g_allocations.load() - before, 0);
  }
}

TEST(Allocation, CounterWorks) {
  const long before = g_allocations.load();
  auto env = make("CartPole-v1");
  EXPECT_GT(g_allocations.load() - before, 0);
}

}  // namespace
}  // namespace spsarl::env
