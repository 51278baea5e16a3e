// The environment registry (see registry.hpp): one table of EnvSpecs and factories behind a mutex,
// the built-ins first, registered exactly as register_env registers a program's own (registration
// happens at start-up; `make` runs when a config is checked and when a runner is built, never per
// step).
#include "spsarl/env/registry.hpp"

#include <array>
#include <algorithm>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

#include "spsarl/env/acrobot.hpp"
#include "spsarl/env/cartpole.hpp"
#include "spsarl/env/mountain_car.hpp"
#include "spsarl/env/mountain_car_continuous.hpp"
#include "spsarl/env/pendulum.hpp"

namespace spsarl::env {
namespace {

// The built-in environments, in the order registered_ids lists them: adding one is adding it here.
template <class... E>
struct EnvList {
  static constexpr std::array<std::string_view, sizeof...(E)> kIds = {E::kId...};
};
using Builtins = EnvList<Acrobot, MountainCar, MountainCarContinuous, CartPole, Pendulum>;
constexpr const auto& kIds = Builtins::kIds;

struct Registered {
  EnvSpec spec;
  EnvFactory factory;
  bool builtin = false;
};

struct Table {
  std::mutex mutex;
  std::vector<Registered> entries;  // in registration order, the built-ins first
};

// One entry, as register_env adds it: the spec validated and its id not taken.
void add(Table& t, EnvSpec spec, EnvFactory factory, bool builtin) {
  validate(spec);
  if (!factory) throw std::invalid_argument("register_env: '" + spec.id + "' has no factory");
  for (const Registered& r : t.entries) {
    if (r.spec.id != spec.id) continue;
    throw std::invalid_argument("register_env: '" + spec.id + "' is " +
                                (r.builtin ? "a built-in environment" : "already registered"));
  }
  t.entries.push_back(Registered{std::move(spec), std::move(factory), builtin});
}

// A built-in's spec is what its instance describes with Gymnasium's TimeLimit (no parameters, no
// return range), and its factory takes the TimeLimit.
template <class E>
void add_builtin(Table& t) {
  EnvFactory factory = [](const EnvSpec&, const Options& o) -> std::unique_ptr<Env> { return std::make_unique<E>(o); };
  add(t, spec_of(E()), std::move(factory), true);
}

template <class... E>
void add_builtins(Table& t, EnvList<E...>) {
  (add_builtin<E>(t), ...);
}

Table& table() {
  static Table t;
  static const bool builtins_added = (add_builtins(t, Builtins{}), true);  // once, thread-safe
  (void)builtins_added;
  return t;
}

// The first difference between what `made` describes and its registered spec, or "".
std::string mismatch(const EnvSpec& spec, const EnvSpec& made) {
  if (made.id != spec.id) return "its id() is '" + made.id + "'";
  if (made.observation_low != spec.observation_low || made.observation_high != spec.observation_high)
    return "its observation bounds differ (" + std::to_string(made.observation_dim()) + " components, the spec has " +
           std::to_string(spec.observation_dim()) + ")";
  if (made.position_indices != spec.position_indices) return "its position indices differ";
  if (made.num_actions != spec.num_actions) return "its number of discrete actions differs";
  if (made.action_low != spec.action_low || made.action_high != spec.action_high) return "its action bounds differ";
  if (made.state_dim != spec.state_dim) return "its state has " + std::to_string(made.state_dim) + " values";
  return {};
}

std::string param_names(const EnvSpec& spec) {
  std::string out;
  for (const auto& [name, value] : spec.params) out += (out.empty() ? "" : ", ") + name;
  return out;
}

// options.params checked against the spec's declared parameters and completed with its defaults.
Options with_params(const Registered& r, const Options& options) {
  const EnvSpec& spec = r.spec;
  Options out = options;
  for (const auto& [name, value] : options.params) {
    if (!spec.params.contains(name))
      throw std::invalid_argument("environment '" + spec.id + "' has no parameter '" + name + "' (" +
                                  (r.builtin             ? std::string("a built-in environment declares none")
                                   : spec.params.empty() ? std::string("it declares none")
                                                         : "its parameters: " + param_names(spec)) +
                                  ")");
  }
  for (const auto& [name, value] : spec.params) out.params.emplace(name, value);  // keeps a given value
  return out;
}

}  // namespace

double Options::param(std::string_view name) const {
  const auto it = params.find(name);
  if (it == params.end())
    throw std::invalid_argument("environment option: no parameter '" + std::string(name) +
                                "' (declare it in the EnvSpec's params)");
  return it->second;
}

std::optional<EnvSpec> registered_spec(std::string_view id) {
  Table& t = table();
  const std::lock_guard lock(t.mutex);
  for (const Registered& r : t.entries)
    if (r.spec.id == id && !r.builtin) return r.spec;
  return std::nullopt;
}

std::span<const std::string_view> builtin_ids() noexcept { return kIds; }

std::vector<std::string> registered_ids() {
  std::vector<std::string> ids;
  Table& t = table();
  const std::lock_guard lock(t.mutex);
  for (const Registered& r : t.entries) ids.push_back(r.spec.id);
  return ids;
}

void register_env(EnvSpec spec, EnvFactory factory) {
  Table& t = table();
  const std::lock_guard lock(t.mutex);
  add(t, std::move(spec), std::move(factory), false);
}

std::unique_ptr<Env> make(std::string_view id, const Options& options) {
  Registered found;
  {
    Table& t = table();
    const std::lock_guard lock(t.mutex);
    const auto it = std::find_if(t.entries.begin(), t.entries.end(), [&](const Registered& r) { return r.spec.id == id; });
    if (it != t.entries.end()) found = *it;  // a copy: the factory runs outside the lock
  }
  if (!found.factory) {
    std::string message = "unknown environment id '" + std::string(id) + "'; known ids:";
    const std::vector<std::string> ids = registered_ids();
    for (std::size_t i = 0; i < ids.size(); ++i) message += (i == 0 ? " " : ", ") + ids[i];
    throw std::invalid_argument(message);
  }
  // A built-in reports a parameter before a bad TimeLimit, a registered one after it.
  if (found.builtin && !options.params.empty()) (void)with_params(found, options);
  if (options.max_episode_steps && *options.max_episode_steps <= 0)
    throw std::invalid_argument(found.spec.id + ": max_episode_steps must be > 0, got " +
                                std::to_string(*options.max_episode_steps));
  std::unique_ptr<Env> e = found.factory(found.spec, with_params(found, options));
  if (!e) throw std::invalid_argument(found.spec.id + ": its factory returned no environment");
  std::string bad = mismatch(found.spec, spec_of(*e));
  const int limit = options.max_episode_steps.value_or(found.spec.max_episode_steps);
  if (bad.empty() && e->max_episode_steps() != limit)
    bad = "its TimeLimit is " + std::to_string(e->max_episode_steps()) + " steps, expected " + std::to_string(limit);
  if (!bad.empty())
    throw std::invalid_argument(found.spec.id + ": the environment does not match its registered spec: " + bad);
  return e;
}

}  // namespace spsarl::env
