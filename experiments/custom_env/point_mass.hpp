// PointMassNoVel-v0: a 1-D point mass to be brought to rest at the origin, seen through a noisy
// position sensor only, next to ten distractor channels. A task that is not one of spsarl's five
// built-in environments and that needs memory.
//
// Dynamics (dt = 0.1): the action pushes with force -1, 0 or +1 (actions 0, 1, 2);
// v <- v + F dt, x <- x + v dt; walls at |x| = 2 stop the mass. The start is x ~ U(-1, 1),
// v ~ U(-0.5, 0.5). Reward -|x| per step, 200 steps an episode, no terminal state: the return
// is minus the summed distance to the origin. Simulated over 500 starts: -279 doing nothing,
// -72 to -76 for the best rules of the position alone (push towards the origin, with or without
// a dead zone), -5 for a rule that also brakes, push = -sign(x + 0.5 v).
//
// Observation (12 values): [0] x plus N(0, 0.001^2) sensor noise; [1] v; [2..11] distractors
// sin(w_i t + phi_i) with w_i = 0.1 (i + 1) and phases phi_i ~ U(0, 2 pi) drawn at reset.
// The partially observable view (`env.observation = "positions"`, the default) keeps 0 and
// 2..11: the velocity is hidden. A force that depends on the position only is conservative,
// so a memoryless policy can only make the mass oscillate; to brake, the policy must infer v
// from how x changes, which the echo-state network's reservoir can.
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "spsarl/env/custom_env.hpp"

namespace point_mass {

class PointMassNoVel final : public spsarl::env::CustomEnv {
 public:
  static constexpr int kDistractors = 10;
  static constexpr double kDt = 0.1;
  static constexpr double kWall = 2.0;
  static constexpr double kMaxSpeed = 2.0;
  static constexpr double kSensorSd = 0.001;

  /// What the registry needs to know: the id, the spaces and the velocity-free components.
  static spsarl::env::EnvSpec spec() {
    spsarl::env::EnvSpec s;
    s.id = "PointMassNoVel-v0";
    s.observation_low = {-kWall, -kMaxSpeed};
    s.observation_high = {kWall, kMaxSpeed};
    s.observation_low.resize(2 + kDistractors, -1.0);
    s.observation_high.resize(2 + kDistractors, 1.0);
    s.position_indices = {0};
    for (int i = 0; i < kDistractors; ++i) s.position_indices.push_back(2 + i);
    s.num_actions = 3;
    s.state_dim = 3 + kDistractors;  // x, v, t, then the distractors' phases
    s.max_episode_steps = 200;
    return s;
  }

  PointMassNoVel(const spsarl::env::EnvSpec& spec, const spsarl::env::Options& options)
      : CustomEnv(spec, options) {}
  [[nodiscard]] std::unique_ptr<Env> clone() const override { return std::make_unique<PointMassNoVel>(*this); }

 protected:
  // Every draw comes from `rng`, the keyed stream of the reset seed: equal seeds give equal
  // episodes on every MPI rank and after a resume.
  void reset_state(spsarl::rng::Stream& rng, std::span<double> state) override {
    state[0] = rng.uniform(-1.0, 1.0);
    state[1] = rng.uniform(-0.5, 0.5);
    state[2] = 0.0;
    for (int i = 0; i < kDistractors; ++i) state[3 + i] = rng.uniform(0.0, 2.0 * std::numbers::pi);
  }

  spsarl::env::Transition transition(std::span<double> state, int action, spsarl::rng::Stream& /*rng*/) override {
    double x = state[0];
    double v = std::clamp(state[1] + static_cast<double>(action - 1) * kDt, -kMaxSpeed, kMaxSpeed);
    x += v * kDt;
    if (std::abs(x) >= kWall) {  // the wall stops the mass
      x = std::copysign(kWall, x);
      v = 0.0;
    }
    state[0] = x;
    state[1] = v;
    state[2] += kDt;
    return {.reward = -std::abs(x), .terminated = false};
  }

  void observe(std::span<const double> state, std::span<double> obs, spsarl::rng::Stream& rng) override {
    obs[0] = std::clamp(state[0] + kSensorSd * rng.normal(), -kWall, kWall);
    obs[1] = state[1];
    for (int i = 0; i < kDistractors; ++i) obs[2 + i] = std::sin(0.1 * (i + 1) * state[2] + state[3 + i]);
  }
};

}  // namespace point_mass
