// The MuJoCo locomotion tasks' cost per env step (built when spsarl has MuJoCo): the bare loop,
// env.step with a fixed action and a reset when the episode ends (frame skip × mj_step and
// mj_rnePostConstraint, the reward and the observation), against the rollout of a linear policy
// with the deterministic head on the full observation (what SPSA's episodes run). Items per
// second are env steps; experiments/benchmarks/locomotion_speed.sh prints the ratio.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "spsarl/env/observation_filter.hpp"
#include "spsarl/env/registry.hpp"
#include "spsarl/mujoco/locomotion.hpp"
#include "spsarl/policy/policy_type.hpp"
#include "spsarl/policy/rollout.hpp"
#include "spsarl/rng/keyed.hpp"

namespace {

std::unique_ptr<spsarl::env::Env> make(const std::string& id) {
  spsarl::mujoco::register_locomotion_envs();
  return spsarl::env::make(id);
}

void BM_BareLoop(benchmark::State& state, const std::string& id) {
  const auto e = make(id);
  std::vector<double> a(static_cast<std::size_t>(e->action_dim()));
  for (std::size_t j = 0; j < a.size(); ++j) a[j] = 0.3 * std::sin(static_cast<double>(j));
  std::uint64_t episode = 0;
  e->reset(episode);
  for (auto _ : state) {
    if (e->step(a).done()) e->reset(++episode);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_LinearRollout(benchmark::State& state, const std::string& id) {
  const auto e = make(id);
  const spsarl::env::ObservationFilter filter(*e, spsarl::env::ObservationMode::kFull);
  spsarl::policy::PolicyConfig base;
  base.type = spsarl::policy::PolicyType::kLinear;
  const auto c = spsarl::policy::policy_config_for(*e, filter, spsarl::policy::HeadKind::kDeterministic, base);
  spsarl::policy::Policy policy(c, spsarl::policy::HeadKind::kDeterministic);
  Eigen::VectorXd theta = Eigen::VectorXd::Constant(spsarl::policy::policy_initial_theta(c, 1).size(), 0.01);
  spsarl::rng::Stream actions(spsarl::rng::Key{.run_seed = 1});
  std::int64_t steps = 0;
  std::uint64_t episode = 0;
  for (auto _ : state) {
    const auto r = spsarl::policy::run_episode(*e, filter, policy, {theta.data(), static_cast<std::size_t>(theta.size())},
                                               episode++, actions);
    steps += r.steps;
  }
  state.SetItemsProcessed(steps);
}

#define SPSARL_TASK(name, id)                                                                \
  BENCHMARK_CAPTURE(BM_BareLoop, name, std::string(id))->Unit(benchmark::kMicrosecond);     \
  BENCHMARK_CAPTURE(BM_LinearRollout, name, std::string(id))->Unit(benchmark::kMillisecond)
SPSARL_TASK(swimmer, "Swimmer-v4");
SPSARL_TASK(hopper, "Hopper-v4");
SPSARL_TASK(half_cheetah, "HalfCheetah-v4");
SPSARL_TASK(walker2d, "Walker2d-v4");
SPSARL_TASK(ant, "Ant-v4");
SPSARL_TASK(humanoid, "Humanoid-v4");

}  // namespace
