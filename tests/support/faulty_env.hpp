// A user-style environment with parameters and deliberate faults, for the tests of env errors,
// check-env and [env.params] (tests/env, tests/config, and the test executable
// tests/app/faulty_env_main.cpp with the whole command line).
//
// Corridor-v0: a walker at x in [0, length] steps left (action 0) or right (action 1) by 0.5;
// it starts at x ~ U(0, 1) and the episode terminates at x >= length; reward -1 a step, TimeLimit
// 40. Observation: [x / length, a noise channel U(-1, 1)], both inside their bounds. Parameters:
//   length      (default 5) the corridor's length
//   fault       0 none, 1 NaN observation (component 1), 2 step throws, 3 reset throws,
//               4 observation component 0 = 1.5 (outside [0, 1]) from fault_step on, 5 NaN reward
//   fault_step  (default 3) the step the fault happens in (for 1, 2, 4, 5)
//   fault_rank  (default -1: every process) only the MPI rank whose OMPI_COMM_WORLD_RANK equals it
#pragma once

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "spsarl/env/custom_env.hpp"

namespace spsarl::testing {

class Corridor final : public env::CustomEnv {
 public:
  static env::EnvSpec spec(std::string id = "Corridor-v0") {
    env::EnvSpec s;
    s.id = std::move(id);
    s.params = {{"length", 5.0}, {"fault", 0.0}, {"fault_step", 3.0}, {"fault_rank", -1.0}};
    s.observation_low = {0.0, -1.0};
    s.observation_high = {1.0, 1.0};
    s.position_indices = {0, 1};
    s.num_actions = 2;
    s.state_dim = 2;  // x, t
    s.max_episode_steps = 40;
    return s;
  }

  Corridor(const env::EnvSpec& s, const env::Options& o)
      : CustomEnv(s, o),
        length_(o.param("length")),
        fault_(static_cast<int>(o.param("fault"))),
        fault_step_(static_cast<int>(o.param("fault_step"))) {
    if (!(length_ > 0.5)) throw std::invalid_argument("Corridor: length must be > 0.5");
    if (const int rank = static_cast<int>(o.param("fault_rank")); rank >= 0) {
      const char* mine = std::getenv("OMPI_COMM_WORLD_RANK");
      if (mine == nullptr || std::atoi(mine) != rank) fault_ = 0;
    }
  }
  [[nodiscard]] std::unique_ptr<Env> clone() const override { return std::make_unique<Corridor>(*this); }
  [[nodiscard]] double length() const noexcept { return length_; }

 protected:
  void reset_state(rng::Stream& rng, std::span<double> state) override {
    if (fault_ == 3) throw std::runtime_error("corridor: reset failed on purpose");
    state[0] = rng.uniform(0.0, 1.0);
    state[1] = 0.0;
  }
  env::Transition transition(std::span<double> state, int action, rng::Stream& /*rng*/) override {
    state[1] += 1.0;
    if (fault_ == 2 && static_cast<int>(state[1]) == fault_step_)
      throw std::runtime_error("corridor: step failed on purpose");
    state[0] = std::max(0.0, state[0] + (action == 1 ? 0.5 : -0.5));
    const double reward =
        fault_ == 5 && static_cast<int>(state[1]) == fault_step_ ? std::numeric_limits<double>::quiet_NaN() : -1.0;
    return {.reward = reward, .terminated = state[0] >= length_};
  }
  void observe(std::span<const double> state, std::span<double> obs, rng::Stream& rng) override {
    const int t = static_cast<int>(state[1]);
    obs[0] = std::min(1.0, state[0] / length_);
    obs[1] = rng.uniform(-1.0, 1.0);
    if (fault_ == 1 && t == fault_step_) obs[1] = std::numeric_limits<double>::quiet_NaN();
    if (fault_ == 4 && t >= fault_step_) obs[0] = 1.5;
  }

 private:
  double length_;
  int fault_;
  int fault_step_;
};

}  // namespace spsarl::testing
