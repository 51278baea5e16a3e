// Error paths of the classic-control environments, out of line so the inline steps stay small.
#include "spsarl/env/classic_control.hpp"

#include <stdexcept>
#include <string>

namespace spsarl::env::detail {

namespace {
std::string name(std::string_view id) { return std::string(id); }
}  // namespace

void throw_step_before_reset(std::string_view id) {
  throw std::logic_error(name(id) + ": step called before reset (or set_state)");
}

void throw_step_after_done(std::string_view id) {
  throw std::logic_error(name(id) +
                         ": step called after the episode ended (terminated or truncated); "
                         "call reset first");
}

void throw_discrete_action_out_of_range(std::string_view id, int action, int n) {
  throw std::invalid_argument(name(id) + ": action " + std::to_string(action) +
                              " is out of range; valid actions are 0.." + std::to_string(n - 1));
}

void throw_wrong_action_kind(std::string_view id, bool env_is_discrete) {
  if (env_is_discrete) {
    throw std::invalid_argument(name(id) +
                                " has a discrete action space: call step(int), not step(span)");
  }
  throw std::invalid_argument(name(id) +
                              " has a continuous action space: call step(span), not step(int)");
}

void throw_wrong_action_size(std::string_view id, std::size_t size, int expected) {
  throw std::invalid_argument(name(id) + ": continuous action has " + std::to_string(size) +
                              " values, expected " + std::to_string(expected));
}

void throw_nan_action(std::string_view id) {
  throw std::invalid_argument(name(id) + ": continuous action is NaN");
}

void throw_wrong_state_size(std::string_view id, std::size_t size, int expected) {
  throw std::invalid_argument(name(id) + ": set_state got " + std::to_string(size) +
                              " values, the state has " + std::to_string(expected));
}

void throw_negative_elapsed(std::string_view id, int elapsed) {
  throw std::invalid_argument(name(id) + ": set_state got elapsed_steps " +
                              std::to_string(elapsed) + ", must be >= 0");
}

int checked_max_episode_steps(std::string_view id, const Options& options, int default_steps) {
  const int steps = options.max_episode_steps.value_or(default_steps);
  if (steps <= 0) {
    throw std::invalid_argument(name(id) + ": max_episode_steps must be > 0, got " +
                                std::to_string(steps));
  }
  return steps;
}

}  // namespace spsarl::env::detail
