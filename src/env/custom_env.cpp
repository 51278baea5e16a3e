// The Env interface of a user-defined environment, built from its EnvSpec (see custom_env.hpp).
// Mirrors the classic-control base (classic_control.hpp): Gymnasium's TimeLimit, a strict
// reset/step order and Box clipping of continuous actions.
#include "spsarl/env/custom_env.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "spsarl/env/classic_control.hpp"

namespace spsarl::env {
namespace {

int time_limit(const EnvSpec& spec, const Options& options) {
  validate(spec);
  return detail::checked_max_episode_steps(spec.id, options, spec.max_episode_steps);
}

}  // namespace

CustomEnv::CustomEnv(EnvSpec spec, const Options& options)
    : max_steps_(time_limit(spec, options)),
      spec_(std::move(spec)),
      state_(static_cast<std::size_t>(spec_.state_dim), 0.0),
      obs_(static_cast<std::size_t>(spec_.observation_dim()), 0.0),
      action_(static_cast<std::size_t>(spec_.action_dim()), 0.0) {}

std::span<const double> CustomEnv::reset(std::uint64_t seed) {
  rng_ = rng::Stream(seed, rng::Purpose::kEnvInternal);
  std::fill(state_.begin(), state_.end(), 0.0);
  reset_state(rng_, state_);
  elapsed_ = 0;
  phase_ = Phase::kRunning;
  observe(state_, obs_, rng_);
  return obs_;
}

void CustomEnv::check_steppable() const {
  if (phase_ == Phase::kRunning) [[likely]]
    return;
  if (phase_ == Phase::kNeedsReset) detail::throw_step_before_reset(spec_.id);
  detail::throw_step_after_done(spec_.id);
}

StepResult CustomEnv::finish(Transition t) {
  observe(state_, obs_, rng_);
  ++elapsed_;
  const StepResult result{t.reward, t.terminated, elapsed_ >= max_steps_};
  if (result.done()) phase_ = Phase::kDone;
  return result;
}

StepResult CustomEnv::step(int action) {
  if (spec_.num_actions == 0) [[unlikely]]
    detail::throw_wrong_action_kind(spec_.id, false);
  if (action < 0 || action >= spec_.num_actions) [[unlikely]]
    detail::throw_discrete_action_out_of_range(spec_.id, action, spec_.num_actions);
  check_steppable();
  return finish(transition(state_, action, rng_));
}

StepResult CustomEnv::step(std::span<const double> action) {
  if (spec_.num_actions > 0) [[unlikely]]
    detail::throw_wrong_action_kind(spec_.id, true);
  if (action.size() != action_.size()) [[unlikely]]
    detail::throw_wrong_action_size(spec_.id, action.size(), spec_.action_dim());
  for (std::size_t i = 0; i < action.size(); ++i) {
    if (std::isnan(action[i])) [[unlikely]]
      detail::throw_nan_action(spec_.id);
    action_[i] = spec_.clip_actions ? std::clamp(action[i], spec_.action_low[i], spec_.action_high[i]) : action[i];
  }
  check_steppable();
  return finish(transition(state_, action_, rng_));
}

void CustomEnv::set_state(std::span<const double> state, std::optional<int> elapsed_steps) {
  if (state.size() != state_.size()) detail::throw_wrong_state_size(spec_.id, state.size(), spec_.state_dim);
  if (elapsed_steps && *elapsed_steps < 0) detail::throw_negative_elapsed(spec_.id, *elapsed_steps);
  std::copy(state.begin(), state.end(), state_.begin());
  if (elapsed_steps) elapsed_ = *elapsed_steps;
  phase_ = Phase::kRunning;
  load_state(state_);
  observe(state_, obs_, rng_);
}

Transition CustomEnv::transition(std::span<double> /*state*/, int /*action*/, rng::Stream& /*rng*/) {
  throw std::logic_error(spec_.id + ": a discrete action space needs transition(state, int, rng)");
}

Transition CustomEnv::transition(std::span<double> /*state*/, std::span<const double> /*action*/,
                                 rng::Stream& /*rng*/) {
  throw std::logic_error(spec_.id + ": a continuous action space needs transition(state, span, rng)");
}

}  // namespace spsarl::env
