// A base class for user-defined environments: it implements the whole Env interface from an
// EnvSpec (spaces, Gymnasium's TimeLimit and strict reset/step order, state and observation
// storage, action checks and clipping), so a new environment supplies only its dynamics:
//
//   class PointMass final : public spsarl::env::CustomEnv {
//    public:
//     PointMass(const spsarl::env::EnvSpec& spec, const spsarl::env::Options& options)
//         : CustomEnv(spec, options) {}
//     std::unique_ptr<Env> clone() const override { return std::make_unique<PointMass>(*this); }
//    protected:
//     void reset_state(spsarl::rng::Stream& rng, std::span<double> state) override;
//     Transition transition(std::span<double> state, int action, spsarl::rng::Stream& rng) override;
//     void observe(std::span<const double> state, std::span<double> obs,
//                  spsarl::rng::Stream& rng) override;
//   };
//
// Randomness: every draw of an episode comes from `rng`, the keyed stream of the reset seed
// (rng::Purpose::kEnvInternal). Equal seeds then give equal episodes on every MPI rank and
// across a resume, which is what spsarl's bit-identity rests on; never use another source.
// Storage is allocated once, in the constructor; reset and step allocate nothing.
// experiments/custom_env/ is a complete example.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "spsarl/env/env.hpp"
#include "spsarl/env/spec.hpp"
#include "spsarl/rng/keyed.hpp"

namespace spsarl::env {

/// What one step of the dynamics returns (the TimeLimit is the base class's business).
struct Transition {
  double reward = 0.0;
  bool terminated = false;  ///< a terminal state of the task itself
};

class CustomEnv : public Env {
 public:
  /// Validates `spec` (env::validate) and applies the TimeLimit of `options` (default: the
  /// spec's). Throws std::invalid_argument on a bad spec or a max_episode_steps <= 0.
  CustomEnv(EnvSpec spec, const Options& options);

  [[nodiscard]] const EnvSpec& spec() const noexcept { return spec_; }

  [[nodiscard]] std::string_view id() const noexcept final { return spec_.id; }
  [[nodiscard]] int observation_dim() const noexcept final { return spec_.observation_dim(); }
  [[nodiscard]] std::span<const double> observation_low() const noexcept final { return spec_.observation_low; }
  [[nodiscard]] std::span<const double> observation_high() const noexcept final { return spec_.observation_high; }
  [[nodiscard]] std::span<const int> position_indices() const noexcept final { return spec_.position_indices; }
  [[nodiscard]] ActionType action_type() const noexcept final { return spec_.action_type(); }
  [[nodiscard]] int num_actions() const noexcept final { return spec_.num_actions; }
  [[nodiscard]] int action_dim() const noexcept final { return spec_.action_dim(); }
  [[nodiscard]] std::span<const double> action_low() const noexcept final { return spec_.action_low; }
  [[nodiscard]] std::span<const double> action_high() const noexcept final { return spec_.action_high; }
  [[nodiscard]] int max_episode_steps() const noexcept final { return max_steps_; }
  [[nodiscard]] int elapsed_steps() const noexcept final { return elapsed_; }
  [[nodiscard]] std::span<const double> observation() const noexcept final { return obs_; }
  [[nodiscard]] std::span<const double> state() const noexcept final { return state_; }

  /// Restarts the keyed stream of `seed`, then reset_state and observe.
  std::span<const double> reset(std::uint64_t seed) final;
  /// Discrete: checks the action is in [0, num_actions) and the order (a step before the first
  /// reset, or after a done() step, throws std::logic_error), then transition.
  StepResult step(int action) final;
  /// Continuous: rejects a wrong size or NaN, clips to the action bounds as Gymnasium does
  /// (unless the spec's clip_actions is false), then transition with the clipped action.
  StepResult step(std::span<const double> action) final;
  /// Copies `state`, then load_state and observe (which may draw from the stream, like a step).
  void set_state(std::span<const double> state, std::optional<int> elapsed_steps = {}) final;

 protected:
  /// Fills `state` (state_dim values, zero on entry) with an initial state drawn from `rng`.
  virtual void reset_state(rng::Stream& rng, std::span<double> state) = 0;
  /// Advances `state` in place by one step. Override the overload of the spec's action type;
  /// the other one is never called (the default throws std::logic_error).
  virtual Transition transition(std::span<double> state, int action, rng::Stream& rng);
  /// `action` has action_dim values, already clipped to the bounds.
  virtual Transition transition(std::span<double> state, std::span<const double> action, rng::Stream& rng);
  /// Called by set_state with the state just copied in, before observe: an environment that
  /// keeps its dynamics elsewhere too (a physics engine's own data) loads the state there.
  virtual void load_state(std::span<const double> /*state*/) {}
  /// Writes the observation of `state` (observation_dim values): after every reset, step and
  /// set_state. Sensor noise, if any, is drawn from `rng`.
  virtual void observe(std::span<const double> state, std::span<double> observation, rng::Stream& rng) = 0;

 private:
  StepResult finish(Transition t);
  void check_steppable() const;

  int max_steps_;  // first: computed (and the spec validated) before spec_ takes the spec
  EnvSpec spec_;
  int elapsed_ = 0;
  enum class Phase : unsigned char { kNeedsReset, kRunning, kDone } phase_ = Phase::kNeedsReset;
  rng::Stream rng_{0, rng::Purpose::kEnvInternal};
  std::vector<double> state_;
  std::vector<double> obs_;
  std::vector<double> action_;  // the clipped continuous action
};

}  // namespace spsarl::env
