// The config key table (private to src/config): every key declared once.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <toml++/toml.h>
#include <vector>

#include "spsarl/config/config.hpp"

namespace spsarl::config::detail {

struct Key {
  std::string section;
  std::string name;     ///< within its section
  std::string meaning;  ///< one line for the reference
  /// Reads the key's TOML value into the config (type and name checks only).
  std::function<void(const toml::node&, Config&, const std::string& source)> read;
  /// The value as resolved() records it.
  std::function<std::string(const Config&)> format;
  /// Range checks of the key alone, once every key is read; throws ConfigError.
  std::function<void(const Config&, const std::string& source)> check;
  /// The TOML literal of a value as `format` wrote it (strings quoted), or nothing when that
  /// text stands for "key absent" (`env.max_episode_steps = default`). Drives resolved_toml().
  std::function<std::optional<std::string>(const std::string& formatted)> toml;
  /// Whether the key means anything for this config (a policy type's own keys); a file that sets
  /// a key that does not apply is refused. Unset: always.
  std::function<bool(const Config&)> applies;
  /// Whether resolved() lists the key. Unset: when it applies.
  std::function<bool(const Config&)> listed;
  [[nodiscard]] std::string full_name() const { return section + "." + name; }
};

/// `text` as a TOML basic string: quoted, with '"', '\\' and control characters escaped.
std::string toml_quote(std::string_view text);

/// Every key, sections in the order run, env, policy, spsa, baseline.
const std::vector<Key>& keys();

/// Where a key's value came from (the file, or the --set that overrode it), for messages.
using SourceOf = std::function<const std::string&(const std::string& key)>;

/// Checks that involve several keys (a head that fits the environment, gains that can learn,
/// ...); throws ConfigError naming the source of the key blamed.
void check_rules(const Config& c, const SourceOf& source_of);

}  // namespace spsarl::config::detail
