// A user-style environment for the tests, built on env::CustomEnv: a random walk on a line with
// `kObs` = 30 observation components (position, velocity, then noise channels drawn from the
// keyed stream), so it exceeds every size the built-in environments have. Discrete (3 actions)
// or continuous (3 action dimensions, only the first one moves the walker).
#pragma once

#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "spsarl/env/custom_env.hpp"

namespace spsarl::env::testing {

class WideEnv final : public CustomEnv {
 public:
  static constexpr int kObs = 30;

  static EnvSpec spec(bool continuous, std::string id = "") {
    EnvSpec s;
    s.id = id.empty() ? (continuous ? "WideContinuous-v0" : "WideDiscrete-v0") : std::move(id);
    s.observation_low.assign(kObs, -1.0);
    s.observation_high.assign(kObs, 1.0);
    s.observation_low[1] = -std::numeric_limits<double>::infinity();  // an unbounded velocity
    s.observation_high[1] = std::numeric_limits<double>::infinity();
    for (int i = 0; i < kObs; ++i) {
      if (i != 1) s.position_indices.push_back(i);
    }
    if (continuous) {
      s.action_low = {-1.0, -2.0, -3.0};
      s.action_high = {1.0, 2.0, 3.0};
    } else {
      s.num_actions = 3;
    }
    s.state_dim = 2;
    s.max_episode_steps = 150;
    return s;
  }

  WideEnv(const EnvSpec& s, const Options& o) : CustomEnv(s, o) {}
  [[nodiscard]] std::unique_ptr<Env> clone() const override { return std::make_unique<WideEnv>(*this); }

  /// The last clipped continuous action transition() received (for the clipping test).
  double last_action[3] = {0, 0, 0};

 protected:
  void reset_state(rng::Stream& rng, std::span<double> state) override { state[0] = rng.uniform(-0.5, 0.5); }
  Transition transition(std::span<double> state, int action, rng::Stream& /*rng*/) override {
    return walk(state, 0.05 * (action - 1));
  }
  Transition transition(std::span<double> state, std::span<const double> action, rng::Stream& /*rng*/) override {
    for (int i = 0; i < 3; ++i) last_action[i] = action[static_cast<std::size_t>(i)];
    return walk(state, 0.05 * action[0]);
  }
  void observe(std::span<const double> state, std::span<double> obs, rng::Stream& rng) override {
    obs[0] = state[0];
    obs[1] = state[1];
    for (std::size_t i = 2; i < obs.size(); ++i) obs[i] = rng.uniform(-1.0, 1.0);
  }

 private:
  static Transition walk(std::span<double> state, double push) {
    state[1] = push;
    state[0] += state[1];
    return Transition{.reward = -std::abs(state[0]), .terminated = std::abs(state[0]) > 1.0};
  }
};

}  // namespace spsarl::env::testing
