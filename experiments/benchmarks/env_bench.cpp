// Raw environment throughput (steps/s, reported as items_per_second): each of the five
// environments through its concrete type (inline, no virtual call), through the virtual Env
// interface, and through the Env interface plus the ObservationFilter. Episodes are reset when
// done; actions follow a fixed pattern so every run does the same work.
#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "spsarl/env/acrobot.hpp"
#include "spsarl/env/cartpole.hpp"
#include "spsarl/env/mountain_car.hpp"
#include "spsarl/env/mountain_car_continuous.hpp"
#include "spsarl/env/observation_filter.hpp"
#include "spsarl/env/pendulum.hpp"
#include "spsarl/env/registry.hpp"

namespace {

using spsarl::env::ActionType;
using spsarl::env::Env;
using spsarl::env::StepResult;

constexpr std::array<int, 8> kDiscretePattern = {0, 1, 2, 2, 1, 0, 2, 0};
constexpr std::array<double, 8> kContinuousPattern = {-1.0, -0.5, 0.0, 0.5, 1.0, 1.5, -1.5, 0.25};

template <class E>
StepResult step_concrete(E& env, std::uint64_t i) {
  if constexpr (requires { env.step_value(0.0f); }) {
    return env.step_value(static_cast<float>(kContinuousPattern[i & 7]));
  } else {
    return env.step(kDiscretePattern[i & 7] % E::kNumActions);
  }
}

template <class E>
void BM_Concrete(benchmark::State& state) {
  E env;
  std::uint64_t seed = 0;
  std::uint64_t i = 0;
  env.reset(seed);
  for (auto _ : state) {
    const StepResult r = step_concrete(env, i++);
    benchmark::DoNotOptimize(r.reward);
    if (r.done()) env.reset(++seed);
  }
  state.SetItemsProcessed(state.iterations());
}

StepResult step_virtual(Env& env, std::uint64_t i) {
  if (env.action_type() == ActionType::kDiscrete) {
    return env.step(kDiscretePattern[i & 7] % env.num_actions());
  }
  const std::array<double, 1> a = {kContinuousPattern[i & 7]};
  return env.step(a);
}

void BM_Virtual(benchmark::State& state, std::string_view id) {
  const std::unique_ptr<Env> env = spsarl::env::make(id);
  std::uint64_t seed = 0;
  std::uint64_t i = 0;
  env->reset(seed);
  for (auto _ : state) {
    const StepResult r = step_virtual(*env, i++);
    benchmark::DoNotOptimize(r.reward);
    if (r.done()) env->reset(++seed);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Filtered(benchmark::State& state, std::string_view id) {
  const std::unique_ptr<Env> env = spsarl::env::make(id);
  const spsarl::env::ObservationFilter filter(*env, spsarl::env::ObservationMode::kPositions);
  std::vector<double> out(static_cast<std::size_t>(filter.output_dim()));
  std::uint64_t seed = 0;
  std::uint64_t i = 0;
  env->reset(seed);
  for (auto _ : state) {
    const StepResult r = step_virtual(*env, i++);
    filter.apply(env->observation(), out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
    if (r.done()) env->reset(++seed);
  }
  state.SetItemsProcessed(state.iterations());
}

}  // namespace

BENCHMARK_TEMPLATE(BM_Concrete, spsarl::env::Acrobot);
BENCHMARK_TEMPLATE(BM_Concrete, spsarl::env::MountainCar);
BENCHMARK_TEMPLATE(BM_Concrete, spsarl::env::MountainCarContinuous);
BENCHMARK_TEMPLATE(BM_Concrete, spsarl::env::CartPole);
BENCHMARK_TEMPLATE(BM_Concrete, spsarl::env::Pendulum);
BENCHMARK_CAPTURE(BM_Virtual, Acrobot, "Acrobot-v1");
BENCHMARK_CAPTURE(BM_Virtual, MountainCar, "MountainCar-v0");
BENCHMARK_CAPTURE(BM_Virtual, MountainCarContinuous, "MountainCarContinuous-v0");
BENCHMARK_CAPTURE(BM_Virtual, CartPole, "CartPole-v1");
BENCHMARK_CAPTURE(BM_Virtual, Pendulum, "Pendulum-v1");
BENCHMARK_CAPTURE(BM_Filtered, Acrobot, "Acrobot-v1");
BENCHMARK_CAPTURE(BM_Filtered, MountainCar, "MountainCar-v0");
BENCHMARK_CAPTURE(BM_Filtered, MountainCarContinuous, "MountainCarContinuous-v0");
BENCHMARK_CAPTURE(BM_Filtered, CartPole, "CartPole-v1");
BENCHMARK_CAPTURE(BM_Filtered, Pendulum, "Pendulum-v1");
