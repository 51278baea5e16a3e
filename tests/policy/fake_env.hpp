// A tiny deterministic environment for the policy tests, independent of the real environments:
// a 1-D walk whose observation is (position, velocity), with a discrete or a continuous action.
#pragma once

#include "spsarl/env/env.hpp"
#include "spsarl/rng/keyed.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace spsarl::policy::testing {

class FakeEnv final : public env::Env {
 public:
  explicit FakeEnv(env::ActionType type, int max_steps = 200) : type_(type), max_steps_(max_steps) {}

  std::string_view id() const noexcept override {
    return type_ == env::ActionType::kDiscrete ? "FakeDiscrete-v0" : "FakeContinuous-v0";
  }
  int observation_dim() const noexcept override { return 2; }
  std::span<const double> observation_low() const noexcept override { return obs_low_; }
  std::span<const double> observation_high() const noexcept override { return obs_high_; }
  std::span<const int> position_indices() const noexcept override { return positions_; }
  env::ActionType action_type() const noexcept override { return type_; }
  int num_actions() const noexcept override { return type_ == env::ActionType::kDiscrete ? 3 : 0; }
  int action_dim() const noexcept override { return type_ == env::ActionType::kDiscrete ? 0 : 1; }
  std::span<const double> action_low() const noexcept override { return act_low_; }
  std::span<const double> action_high() const noexcept override { return act_high_; }
  int max_episode_steps() const noexcept override { return max_steps_; }
  int elapsed_steps() const noexcept override { return steps_; }

  std::span<const double> reset(std::uint64_t seed) override {
    rng::Stream s(seed, rng::Purpose::kEnvInternal);
    state_ = {s.uniform(-0.5, 0.5), 0.0};
    steps_ = 0;
    return state_;
  }
  env::StepResult step(int action) override {
    if (type_ != env::ActionType::kDiscrete || action < 0 || action > 2)
      throw std::invalid_argument("FakeEnv: bad discrete action");
    return advance(static_cast<double>(action - 1));
  }
  env::StepResult step(std::span<const double> action) override {
    if (type_ != env::ActionType::kContinuous || action.size() != 1 || std::isnan(action[0]))
      throw std::invalid_argument("FakeEnv: bad continuous action");
    return advance(std::clamp(action[0], -1.0, 1.0));
  }
  std::span<const double> observation() const noexcept override { return state_; }
  std::span<const double> state() const noexcept override { return state_; }
  void set_state(std::span<const double> s, std::optional<int> elapsed) override {
    state_ = {s[0], s[1]};
    if (elapsed) steps_ = *elapsed;
  }
  std::unique_ptr<env::Env> clone() const override { return std::make_unique<FakeEnv>(*this); }

 private:
  env::StepResult advance(double force) {
    state_[1] = 0.9 * state_[1] + 0.01 * force;
    state_[0] += state_[1];
    ++steps_;
    env::StepResult r;
    r.reward = -1.0 + 0.1 * force * force;
    r.terminated = state_[0] > 1.0 || state_[0] < -1.0;
    r.truncated = steps_ >= max_steps_;
    return r;
  }

  env::ActionType type_;
  int max_steps_;
  int steps_ = 0;
  std::array<double, 2> state_{0.0, 0.0};
  std::array<double, 2> obs_low_{-1.0, -1.0};
  std::array<double, 2> obs_high_{1.0, 1.0};
  std::array<int, 1> positions_{0};
  std::array<double, 1> act_low_{-1.0};
  std::array<double, 1> act_high_{1.0};
};

}  // namespace spsarl::policy::testing
