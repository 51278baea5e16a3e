// `spsarl check-env` (see check_env.hpp): options to env::Options, the report to stdout.
#include "app/check_env.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "app/console.hpp"
#include "spsarl/config/config.hpp"
#include "spsarl/env/env_check.hpp"

namespace spsarl::app {
namespace {

std::uint64_t parse_u64(const std::string& text) {
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc{} || end != text.data() + text.size() || text.empty())
    throw std::invalid_argument(fmt::format("--seed {}: expected an integer 0 .. 2^64-1", text));
  return v;
}

double parse_number(const std::string& key, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v))
    throw std::invalid_argument(fmt::format("--set {}={}: expected a finite number", key, text));
  return v;
}

// Without a config, the env keys alone: env.params.NAME=V and env.max_episode_steps=N. Whether
// the environment declares NAME is env::make's check (a failed "make" item).
env::Options options_from_sets(const std::vector<std::string>& sets) {
  env::Options o;
  for (const std::string& s : sets) {
    const auto eq = s.find('=');
    const std::string key = s.substr(0, eq), value = eq == std::string::npos ? "" : s.substr(eq + 1);
    if (eq != std::string::npos && key.rfind("env.params.", 0) == 0 && key.size() > 11) {
      o.params[key.substr(11)] = parse_number(key, value);
    } else if (eq != std::string::npos && key == "env.max_episode_steps") {
      const double n = parse_number(key, value);
      if (n != std::floor(n) || n < 1 || n > 2147483647.0)
        throw std::invalid_argument(fmt::format("--set {}: expected a positive integer", s));
      o.max_episode_steps = static_cast<int>(n);
    } else {
      throw std::invalid_argument(fmt::format(
          "--set {}: check-env takes env.params.NAME=VALUE and env.max_episode_steps=N (or use --config)", s));
    }
  }
  return o;
}

const char* label(env::EnvCheckItem::Status s) {
  switch (s) {
    case env::EnvCheckItem::Status::kOk:
      return "ok  ";
    case env::EnvCheckItem::Status::kWarn:
      return "warn";
    case env::EnvCheckItem::Status::kFail:
      return "FAIL";
  }
  return "?";
}

}  // namespace

int run_check_env(const CheckEnvOptions& options) {
  std::string id = options.id;
  env::Options env_options;
  std::uint64_t seed = 0;
  try {
    seed = parse_u64(options.seed);
    if (options.episodes < 1 || options.episodes > 1000000)
      throw std::invalid_argument(fmt::format("--episodes {}: expected 1 .. 1000000", options.episodes));
    if (options.config) {
      const config::Config c = config::load_config(*options.config, options.sets);
      if (!id.empty() && id != c.env.id)
        throw std::invalid_argument(fmt::format("ID {} differs from env.id {} of {}: give one of them", id, c.env.id,
                                                options.config->string()));
      id = c.env.id;
      env_options = c.env.options();
    } else {
      if (id.empty()) throw std::invalid_argument("give an environment id, or --config");
      env_options = options_from_sets(options.sets);
    }
  } catch (const std::exception& e) {
    console::err("spsarl check-env: error: {}\n", e.what());
    return 1;
  }
  const env::EnvCheckReport r = env::check_env(id, env_options, seed, options.episodes);
  std::string text = fmt::format("check-env {}{}\n", r.id, r.description.empty() ? "" : " (" + r.description + ")");
  for (const env::EnvCheckItem& item : r.items)
    text += fmt::format("  {}  {}: {}\n", label(item.status), item.name, item.detail);
  const int failures = r.count(env::EnvCheckItem::Status::kFail), warnings = r.count(env::EnvCheckItem::Status::kWarn);
  text += fmt::format("check-env {}: {} ({} failed, {} warning{})\n", r.id, r.passed() ? "passed" : "FAILED", failures,
                      warnings, warnings == 1 ? "" : "s");
  if (!console::write_result(stdout, text)) {
    console::err("spsarl check-env: error: could not write the report to stdout\n");
    return 1;
  }
  return r.passed() ? 0 : 1;
}

}  // namespace spsarl::app
