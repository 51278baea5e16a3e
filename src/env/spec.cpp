// EnvSpec checks (see spec.hpp): every way a spec can be inconsistent is refused at registration,
// with the id and the field, so a user's mistake never reaches a run.
#include "spsarl/env/spec.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>
#include <string>

#include "spsarl/env/custom_env.hpp"

namespace spsarl::env {
namespace {

[[noreturn]] void fail(const EnvSpec& spec, const std::string& what) {
  throw std::invalid_argument("environment '" + spec.id + "': " + what);
}

// One Box: equal sizes, no NaN, low <= high; `finite` also refuses infinite or empty intervals.
void check_box(const EnvSpec& spec, const char* name, const std::vector<double>& low,
               const std::vector<double>& high, bool finite) {
  if (low.size() != high.size())
    fail(spec, std::string(name) + "_low has " + std::to_string(low.size()) + " values but " + name + "_high has " +
                   std::to_string(high.size()));
  for (std::size_t i = 0; i < low.size(); ++i) {
    const std::string at = std::string(name) + " bound " + std::to_string(i);
    if (std::isnan(low[i]) || std::isnan(high[i])) fail(spec, at + " is NaN");
    if (low[i] > high[i]) fail(spec, at + ": low " + std::to_string(low[i]) + " > high " + std::to_string(high[i]));
    if (finite && !(std::isfinite(low[i]) && std::isfinite(high[i]) && low[i] < high[i]))
      fail(spec, at + " must be a finite interval with low < high");
  }
}

void check_positions(const EnvSpec& spec) {
  const int n = spec.observation_dim();
  if (spec.position_indices.empty())
    fail(spec, "position_indices is empty: name the observation components without velocity");
  std::vector<int> seen = spec.position_indices;
  std::sort(seen.begin(), seen.end());
  for (std::size_t i = 0; i < seen.size(); ++i) {
    if (seen[i] < 0 || seen[i] >= n)
      fail(spec, "position index " + std::to_string(seen[i]) + " is outside 0.." + std::to_string(n - 1));
    if (i > 0 && seen[i] == seen[i - 1]) fail(spec, "position index " + std::to_string(seen[i]) + " is repeated");
  }
}

}  // namespace

void validate(const EnvSpec& spec) {
  if (spec.id.empty()) throw std::invalid_argument("environment spec: the id is empty");
  for (const char ch : spec.id) {
    if (std::isspace(static_cast<unsigned char>(ch)) || std::iscntrl(static_cast<unsigned char>(ch)))
      fail(spec, "the id contains whitespace or a control character");
  }
  for (const auto& [name, value] : spec.params) {
    const bool word = !name.empty() && std::all_of(name.begin(), name.end(), [](char ch) {
      return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_';
    });
    if (!word) fail(spec, "parameter name '" + name + "' must be letters, digits and '_'");
    if (!std::isfinite(value)) fail(spec, "parameter '" + name + "' has a default that is not finite");
  }
  if (spec.observation_low.empty()) fail(spec, "the observation space is empty");
  check_box(spec, "observation", spec.observation_low, spec.observation_high, false);
  check_positions(spec);
  if (spec.num_actions < 0) fail(spec, "num_actions is negative");
  if (spec.num_actions > 0 && (!spec.action_low.empty() || !spec.action_high.empty()))
    fail(spec, "a discrete action space (num_actions > 0) has no action bounds");
  if (spec.num_actions == 0 && spec.action_low.empty())
    fail(spec, "no action space: set num_actions (discrete) or action_low/action_high (continuous)");
  check_box(spec, "action", spec.action_low, spec.action_high, true);
  if (spec.state_dim < 1) fail(spec, "state_dim must be at least 1");
  if (spec.max_episode_steps < 1) fail(spec, "max_episode_steps must be at least 1");
  if (const auto& r = spec.return_range; r && !(std::isfinite(r->low) && std::isfinite(r->high) && r->low < r->high))
    fail(spec, "return_range must be finite with low < high, got [" + std::to_string(r->low) + ", " +
                   std::to_string(r->high) + "]");
}

EnvSpec spec_of(const Env& env) {
  const auto vec = [](auto span) { return std::vector<typename decltype(span)::value_type>(span.begin(), span.end()); };
  EnvSpec s;
  s.id = std::string(env.id());
  s.observation_low = vec(env.observation_low());
  s.observation_high = vec(env.observation_high());
  s.position_indices = vec(env.position_indices());
  s.num_actions = env.num_actions();
  s.action_low = vec(env.action_low());
  s.action_high = vec(env.action_high());
  s.state_dim = static_cast<int>(env.state().size());
  s.max_episode_steps = env.max_episode_steps();
  s.return_range = declared_return_range(env);
  if (const auto* custom = dynamic_cast<const CustomEnv*>(&env)) s.clip_actions = custom->spec().clip_actions;
  return s;
}

std::optional<ReturnRange> declared_return_range(const Env& env) {
  const auto* custom = dynamic_cast<const CustomEnv*>(&env);
  return custom != nullptr ? custom->spec().return_range : std::nullopt;
}

}  // namespace spsarl::env
