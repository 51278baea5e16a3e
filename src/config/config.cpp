// TOML loading, --set overrides and validation of the run configuration.
#include "spsarl/config/config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <memory>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "spsarl/env/env.hpp"
#include "spsarl/env/registry.hpp"
#include "toml_guard.hpp"

namespace spsarl::config {
namespace {

// The schema: every key a section accepts. Anything else is an unknown key.
const std::map<std::string, std::set<std::string>>& schema() {
  static const std::map<std::string, std::set<std::string>> s = {
      {"run", {"name", "iterations", "seed", "method", "flush_every", "checkpoint_every",
               "hash_check_every"}},
      {"env", {"id", "max_episode_steps", "observation"}},
      {"policy", {"head", "reservoir_size", "input_connectivity", "reservoir_connectivity",
                  "spectral_radius", "leaking_rate", "output_scaling"}},
      {"spsa", {"variant", "l", "c", "L", "alpha", "gamma", "directions",
                "episodes_per_evaluation", "common_random_numbers", "keep_sparsity", "schedule",
                "evaluation_episodes"}},
      {"baseline", {"discount", "learning_rate", "epsilon_start", "epsilon_end",
                    "epsilon_decay_iterations", "q_init", "actor_learning_rate",
                    "critic_learning_rate", "entropy_bonus", "rmsprop_decay", "rmsprop_epsilon",
                    "adam_beta1", "adam_beta2", "adam_epsilon", "bootstrap_terminal"}},
  };
  return s;
}

const std::set<std::string> kVariants = {"output", "all", "alternating"};

[[noreturn]] void fail(const std::string& source, const std::string& key, const std::string& why) {
  throw ConfigError(fmt::format("{}: {}: {}", source, key, why));
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    default: return "a date/time";
  }
}

// Reads typed values from one parsed document, remembering the file name for messages.
class Reader {
 public:
  Reader(const toml::table& root, std::string source) : root_(root), source_(std::move(source)) {}

  const toml::node* find(const std::string& section, const std::string& key) const {
    const toml::node* s = root_.get(section);
    if (s == nullptr || !s->is_table()) return nullptr;
    return s->as_table()->get(key);
  }

  void read(const std::string& section, const std::string& key, std::string& out) const {
    if (const toml::node* n = find(section, key)) {
      if (!n->is_string()) wrong_type(section, key, *n, "a string");
      out = **n->as_string();
    }
  }
  void read(const std::string& section, const std::string& key, bool& out) const {
    if (const toml::node* n = find(section, key)) {
      if (!n->is_boolean()) wrong_type(section, key, *n, "a boolean (true or false)");
      out = **n->as_boolean();
    }
  }
  void read(const std::string& section, const std::string& key, double& out) const {
    if (const toml::node* n = find(section, key)) out = number(section, key, *n);
  }
  template <typename Int>
    requires std::is_integral_v<Int>
  void read(const std::string& section, const std::string& key, Int& out) const {
    if (const toml::node* n = find(section, key)) {
      if (!n->is_integer()) wrong_type(section, key, *n, "an integer");
      const std::int64_t v = **n->as_integer();
      if (std::is_unsigned_v<Int> && v < 0) fail(source_, section + "." + key, "must not be negative");
      if (v < static_cast<std::int64_t>(std::numeric_limits<Int>::min()) ||
          static_cast<std::uint64_t>(v) > static_cast<std::uint64_t>(std::numeric_limits<Int>::max()))
        fail(source_, section + "." + key, fmt::format("{} is out of range", v));
      out = static_cast<Int>(v);
    }
  }

  double number(const std::string& section, const std::string& key, const toml::node& n) const {
    if (n.is_integer()) return static_cast<double>(**n.as_integer());
    if (n.is_floating_point()) return **n.as_floating_point();
    wrong_type(section, key, n, "a number");
  }

  [[noreturn]] void wrong_type(const std::string& section, const std::string& key,
                               const toml::node& n, const char* want) const {
    fail(source_, section + "." + key, fmt::format("expected {}, got {}", want, type_name(n)));
  }

  const std::string& source() const { return source_; }

 private:
  const toml::table& root_;
  std::string source_;
};

// "section.key=value": the value is parsed as TOML; a bare word that is not valid TOML
// (for example `--set spsa.variant=all`) is taken as a string, which is what a user means.
void apply_override(toml::table& root, const std::string& assignment, const std::string& source) {
  const auto eq = assignment.find('=');
  const auto dot = assignment.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq)
    throw ConfigError(fmt::format("--set {}: expected section.key=value", assignment));
  const std::string section = assignment.substr(0, dot);
  const std::string key = assignment.substr(dot + 1, eq - dot - 1);
  const std::string value = assignment.substr(eq + 1);
  if (section.empty() || key.empty())
    throw ConfigError(fmt::format("--set {}: expected section.key=value", assignment));
  toml::table parsed{{"v", value}};  // a value that is not TOML is a bare word
  // Text toml++ cannot take safely (toml_guard.hpp) is not TOML either.
  if (const std::string text = "v = " + value; !detail::non_ascii_outside_strings(text)) {
    try {
      parsed = toml::parse(text);
    } catch (const toml::parse_error&) {
    }
  }
  if (!root.contains(section)) root.insert(section, toml::table{});
  toml::node* s = root.get(section);
  if (!s->is_table()) fail(source, section, "is not a table");
  s->as_table()->insert_or_assign(key, *parsed.get("v"));
}

void check_known_keys(const toml::table& root, const std::string& source) {
  for (const auto& [k, node] : root) {
    const std::string section(k.str());
    const auto it = schema().find(section);
    if (it == schema().end()) {
      std::string known;
      for (const auto& [name, keys] : schema()) known += (known.empty() ? "" : ", ") + name;
      fail(source, section, fmt::format("unknown section (known: {})", known));
    }
    if (!node.is_table()) fail(source, section, "must be a table ([" + section + "])");
    for (const auto& [kk, v] : *node.as_table()) {
      const std::string key(kk.str());
      if (!it->second.contains(key)) {
        std::string known;
        for (const auto& name : it->second) known += (known.empty() ? "" : ", ") + name;
        fail(source, section + "." + key, fmt::format("unknown key (known in [{}]: {})", section, known));
      }
    }
  }
}

void read_learning_rate(const Reader& r, SpsaSection& spsa) {
  const toml::node* n = r.find("spsa", "l");
  if (n == nullptr) return;
  if (const toml::table* t = n->as_table()) {
    for (const auto& [kk, v] : *t) {
      const std::string variant(kk.str());
      if (!kVariants.contains(variant))
        fail(r.source(), "spsa.l." + variant, "unknown variant (known: output, all, alternating)");
      spsa.l_per_variant[variant] = r.number("spsa", "l." + variant, v);
    }
    if (!spsa.l_per_variant.contains(spsa.variant))
      fail(r.source(), "spsa.l", "has no learning rate for the selected variant '" + spsa.variant + "'");
  } else {
    spsa.l = r.number("spsa", "l", *n);
  }
}

void validate(const Config& c) {
  const std::string& src = c.source_name;
  auto positive = [&](const char* key, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) fail(src, key, fmt::format("must be positive and finite, got {}", v));
  };
  auto at_least = [&](const char* key, std::int64_t v, std::int64_t lo) {
    if (v < lo) fail(src, key, fmt::format("must be at least {}, got {}", lo, v));
  };
  auto unit_interval = [&](const char* key, double v, bool zero_ok) {
    if (!(zero_ok ? v >= 0.0 : v > 0.0) || !(v <= 1.0))
      fail(src, key, fmt::format("must be in {}0, 1], got {}", zero_ok ? "[" : "(", v));
  };
  auto one_of = [&](const char* key, const std::string& v, std::initializer_list<const char*> ok) {
    std::string list;
    for (const char* o : ok) {
      if (v == o) return;
      list += (list.empty() ? "" : ", ") + std::string(o);
    }
    fail(src, key, fmt::format("'{}' is not one of: {}", v, list));
  };

  if (c.run.name.empty()) fail(src, "run.name", "must not be empty");
  for (char ch : c.run.name)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.'))
      fail(src, "run.name", "may contain only letters, digits, '_', '-' and '.'");
  at_least("run.iterations", c.run.iterations, 1);
  one_of("run.method", c.run.method, {"spsa", "q", "sarsa", "actor_critic"});
  at_least("run.flush_every", c.run.flush_every, 1);
  at_least("run.checkpoint_every", c.run.checkpoint_every, 1);
  at_least("run.hash_check_every", c.run.hash_check_every, 1);

  std::unique_ptr<env::Env> e;
  try {
    e = env::make(c.env.id, env::Options{.max_episode_steps = c.env.max_episode_steps});
  } catch (const std::invalid_argument& ex) {
    fail(src, c.env.max_episode_steps && *c.env.max_episode_steps <= 0 ? "env.max_episode_steps" : "env.id", ex.what());
  }
  one_of("env.observation", c.env.observation, {"positions", "full"});

  one_of("policy.head", c.policy.head, {"greedy", "softmax", "gaussian"});
  const bool continuous = e->action_type() == env::ActionType::kContinuous;
  if (continuous != (c.policy.head == "gaussian"))
    fail(src, "policy.head",
         fmt::format("'{}' does not fit {} ({} actions): use {}", c.policy.head, c.env.id,
                     continuous ? "continuous" : "discrete",
                     continuous ? "gaussian" : "greedy or softmax"));
  at_least("policy.reservoir_size", c.policy.reservoir_size, 1);
  unit_interval("policy.input_connectivity", c.policy.input_connectivity, false);
  unit_interval("policy.reservoir_connectivity", c.policy.reservoir_connectivity, false);
  positive("policy.spectral_radius", c.policy.spectral_radius);
  unit_interval("policy.leaking_rate", c.policy.leaking_rate, false);
  positive("policy.output_scaling", c.policy.output_scaling);

  one_of("spsa.variant", c.spsa.variant, {"output", "all", "alternating"});
  positive("spsa.l", c.spsa.l);
  for (const auto& [v, l] : c.spsa.l_per_variant) {
    const std::string key = "spsa.l." + v;
    positive(key.c_str(), l);
  }
  positive("spsa.c", c.spsa.c);
  if (!(c.spsa.L >= 0.0) || !std::isfinite(c.spsa.L))
    fail(src, "spsa.L", fmt::format("must be non-negative and finite, got {}", c.spsa.L));
  positive("spsa.alpha", c.spsa.alpha);
  positive("spsa.gamma", c.spsa.gamma);
  at_least("spsa.directions", c.spsa.directions, 1);
  at_least("spsa.episodes_per_evaluation", c.spsa.episodes_per_evaluation, 1);
  at_least("spsa.evaluation_episodes", c.spsa.evaluation_episodes, 1);
  one_of("spsa.schedule", c.spsa.schedule, {"cyclic", "random"});

  // The baselines' heads: Q/SARSA act greedily on Q (discrete actions), actor-critic samples.
  if ((c.run.method == "q" || c.run.method == "sarsa") && c.policy.head != "greedy")
    fail(src, "policy.head", fmt::format("run.method '{}' acts greedily on Q: use 'greedy', got '{}'",
                                         c.run.method, c.policy.head));
  if (c.run.method == "actor_critic" && c.policy.head == "greedy")
    fail(src, "policy.head", "run.method 'actor_critic' needs a stochastic head: 'softmax' or 'gaussian'");
  const BaselineSection& b = c.baseline;
  unit_interval("baseline.discount", b.discount, true);
  positive("baseline.learning_rate", b.learning_rate);
  unit_interval("baseline.epsilon_start", b.epsilon_start, true);
  unit_interval("baseline.epsilon_end", b.epsilon_end, true);
  at_least("baseline.epsilon_decay_iterations", b.epsilon_decay_iterations, 0);
  one_of("baseline.q_init", b.q_init, {"output", "zero"});
  positive("baseline.actor_learning_rate", b.actor_learning_rate);
  positive("baseline.critic_learning_rate", b.critic_learning_rate);
  if (!(b.entropy_bonus >= 0.0) || !std::isfinite(b.entropy_bonus))
    fail(src, "baseline.entropy_bonus", fmt::format("must be non-negative and finite, got {}", b.entropy_bonus));
  auto decay = [&](const char* key, double v) {  // a moment decay: [0, 1)
    if (!(v >= 0.0 && v < 1.0)) fail(src, key, fmt::format("must be in [0, 1), got {}", v));
  };
  decay("baseline.rmsprop_decay", b.rmsprop_decay);
  decay("baseline.adam_beta1", b.adam_beta1);
  decay("baseline.adam_beta2", b.adam_beta2);
  positive("baseline.rmsprop_epsilon", b.rmsprop_epsilon);
  positive("baseline.adam_epsilon", b.adam_epsilon);
}

std::string fmt_double(double v) { return fmt::format("{}", v); }  // shortest round-trip form

}  // namespace

Config parse_config(const std::string& text, const std::string& source_name,
                    const std::vector<std::string>& overrides) {
  if (const auto at = detail::non_ascii_outside_strings(text))
    throw ConfigError(fmt::format("{}:{}:{}: invalid TOML: a non-ASCII character outside a string or comment (or after a backslash)",
                                  source_name, at->line, at->column));
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw ConfigError(fmt::format("{}:{}:{}: invalid TOML: {}", source_name, where.line,
                                  where.column, e.description()));
  }
  for (const std::string& o : overrides) apply_override(root, o, source_name);
  check_known_keys(root, source_name);

  Config c;
  c.source_name = source_name;
  c.source_text = text;
  c.overrides = overrides;
  const Reader r(root, source_name);
  r.read("run", "name", c.run.name);
  r.read("run", "iterations", c.run.iterations);
  r.read("run", "seed", c.run.seed);
  r.read("run", "method", c.run.method);
  r.read("run", "flush_every", c.run.flush_every);
  r.read("run", "checkpoint_every", c.run.checkpoint_every);
  r.read("run", "hash_check_every", c.run.hash_check_every);

  r.read("env", "id", c.env.id);
  if (r.find("env", "max_episode_steps")) {
    int steps = 0;
    r.read("env", "max_episode_steps", steps);
    if (steps <= 0) fail(source_name, "env.max_episode_steps", fmt::format("must be positive, got {}", steps));
    c.env.max_episode_steps = steps;
  }
  r.read("env", "observation", c.env.observation);

  r.read("policy", "head", c.policy.head);
  r.read("policy", "reservoir_size", c.policy.reservoir_size);
  r.read("policy", "input_connectivity", c.policy.input_connectivity);
  r.read("policy", "reservoir_connectivity", c.policy.reservoir_connectivity);
  r.read("policy", "spectral_radius", c.policy.spectral_radius);
  r.read("policy", "leaking_rate", c.policy.leaking_rate);
  r.read("policy", "output_scaling", c.policy.output_scaling);

  r.read("spsa", "variant", c.spsa.variant);
  read_learning_rate(r, c.spsa);
  r.read("spsa", "c", c.spsa.c);
  r.read("spsa", "L", c.spsa.L);
  r.read("spsa", "alpha", c.spsa.alpha);
  r.read("spsa", "gamma", c.spsa.gamma);
  r.read("spsa", "directions", c.spsa.directions);
  r.read("spsa", "episodes_per_evaluation", c.spsa.episodes_per_evaluation);
  r.read("spsa", "common_random_numbers", c.spsa.common_random_numbers);
  r.read("spsa", "keep_sparsity", c.spsa.keep_sparsity);
  r.read("spsa", "schedule", c.spsa.schedule);
  r.read("spsa", "evaluation_episodes", c.spsa.evaluation_episodes);

  BaselineSection& b = c.baseline;
  r.read("baseline", "discount", b.discount);
  r.read("baseline", "learning_rate", b.learning_rate);
  r.read("baseline", "epsilon_start", b.epsilon_start);
  r.read("baseline", "epsilon_end", b.epsilon_end);
  r.read("baseline", "epsilon_decay_iterations", b.epsilon_decay_iterations);
  r.read("baseline", "q_init", b.q_init);
  r.read("baseline", "actor_learning_rate", b.actor_learning_rate);
  r.read("baseline", "critic_learning_rate", b.critic_learning_rate);
  r.read("baseline", "entropy_bonus", b.entropy_bonus);
  r.read("baseline", "rmsprop_decay", b.rmsprop_decay);
  r.read("baseline", "rmsprop_epsilon", b.rmsprop_epsilon);
  r.read("baseline", "adam_beta1", b.adam_beta1);
  r.read("baseline", "adam_beta2", b.adam_beta2);
  r.read("baseline", "adam_epsilon", b.adam_epsilon);
  r.read("baseline", "bootstrap_terminal", b.bootstrap_terminal);

  validate(c);
  return c;
}

Config load_config(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw ConfigError(fmt::format("{}: config file not found", path.string()));
  if (std::filesystem::is_directory(path, ec))
    throw ConfigError(fmt::format("{}: is a directory, not a config file", path.string()));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(fmt::format("{}: cannot read config file", path.string()));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ConfigError(fmt::format("{}: error while reading config file", path.string()));
  return parse_config(text.str(), path.string(), overrides);
}

std::vector<std::pair<std::string, std::string>> Config::resolved() const {
  std::vector<std::pair<std::string, std::string>> out = {
      {"run.name", run.name},
      {"run.iterations", std::to_string(run.iterations)},
      {"run.seed", std::to_string(run.seed)},
      {"run.method", run.method},
      {"run.flush_every", std::to_string(run.flush_every)},
      {"run.checkpoint_every", std::to_string(run.checkpoint_every)},
      {"run.hash_check_every", std::to_string(run.hash_check_every)},
      {"env.id", env.id},
      {"env.max_episode_steps", env.max_episode_steps ? std::to_string(*env.max_episode_steps) : "default"},
      {"env.observation", env.observation},
      {"policy.head", policy.head},
      {"policy.reservoir_size", std::to_string(policy.reservoir_size)},
      {"policy.input_connectivity", fmt_double(policy.input_connectivity)},
      {"policy.reservoir_connectivity", fmt_double(policy.reservoir_connectivity)},
      {"policy.spectral_radius", fmt_double(policy.spectral_radius)},
      {"policy.leaking_rate", fmt_double(policy.leaking_rate)},
      {"policy.output_scaling", fmt_double(policy.output_scaling)},
      {"spsa.variant", spsa.variant},
      {"spsa.l", fmt_double(spsa.learning_rate())},
      {"spsa.c", fmt_double(spsa.c)},
      {"spsa.L", fmt_double(spsa.L)},
      {"spsa.alpha", fmt_double(spsa.alpha)},
      {"spsa.gamma", fmt_double(spsa.gamma)},
      {"spsa.directions", std::to_string(spsa.directions)},
      {"spsa.episodes_per_evaluation", std::to_string(spsa.episodes_per_evaluation)},
      {"spsa.common_random_numbers", spsa.common_random_numbers ? "true" : "false"},
      {"spsa.keep_sparsity", spsa.keep_sparsity ? "true" : "false"},
      {"spsa.schedule", spsa.schedule},
      {"spsa.evaluation_episodes", std::to_string(spsa.evaluation_episodes)},
      {"baseline.discount", fmt_double(baseline.discount)},
      {"baseline.learning_rate", fmt_double(baseline.learning_rate)},
      {"baseline.epsilon_start", fmt_double(baseline.epsilon_start)},
      {"baseline.epsilon_end", fmt_double(baseline.epsilon_end)},
      {"baseline.epsilon_decay_iterations", std::to_string(baseline.epsilon_decay_iterations)},
      {"baseline.q_init", baseline.q_init},
      {"baseline.actor_learning_rate", fmt_double(baseline.actor_learning_rate)},
      {"baseline.critic_learning_rate", fmt_double(baseline.critic_learning_rate)},
      {"baseline.entropy_bonus", fmt_double(baseline.entropy_bonus)},
      {"baseline.rmsprop_decay", fmt_double(baseline.rmsprop_decay)},
      {"baseline.rmsprop_epsilon", fmt_double(baseline.rmsprop_epsilon)},
      {"baseline.adam_beta1", fmt_double(baseline.adam_beta1)},
      {"baseline.adam_beta2", fmt_double(baseline.adam_beta2)},
      {"baseline.adam_epsilon", fmt_double(baseline.adam_epsilon)},
      {"baseline.bootstrap_terminal", baseline.bootstrap_terminal ? "true" : "false"},
  };
  std::sort(out.begin(), out.end());
  return out;
}

std::string Config::hash() const {
  // FNV-1a over "key=value\n" lines: stable across platforms and builds, unlike std::hash.
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const auto& [k, v] : resolved()) {
    for (char ch : k + "=" + v + "\n") {
      h ^= static_cast<unsigned char>(ch);
      h *= 0x100000001b3ull;
    }
  }
  return fmt::format("{:016x}", h);
}

std::vector<std::string> diff_configs(const Config& a, const Config& b) {
  const auto ra = a.resolved(), rb = b.resolved();
  std::vector<std::string> out;
  for (std::size_t i = 0; i < ra.size() && i < rb.size(); ++i)
    if (ra[i].second != rb[i].second)
      out.push_back(fmt::format("{}: {} -> {}", ra[i].first, ra[i].second, rb[i].second));
  return out;
}

}  // namespace spsarl::config
