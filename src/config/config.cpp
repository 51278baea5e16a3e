// TOML loading, --set overrides, validation and the resolved view of the run configuration,
// all driven by the key table (keys.cpp).
#include "spsarl/config/config.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <set>
#include <toml++/toml.h>

#include "keys.hpp"
#include "spsarl/core/hash.hpp"
#include "spsarl/version.hpp"
#include "toml_guard.hpp"
#include "toml_value.hpp"

namespace spsarl::config {

std::string_view to_string(Method m) noexcept { return core::enum_name(m); }
std::string_view to_string(QInit q) noexcept { return core::enum_name(q); }
std::string_view to_string(MpiSchedule s) noexcept { return core::enum_name(s); }

namespace detail {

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

}  // namespace detail

namespace {

using detail::Key;
using detail::keys;

// `[env.params]` is read apart from the key table: its names are the environment's (EnvSpec::params).
constexpr std::string_view kParamsPrefix = "params.";
constexpr std::string_view kParamsKey = "env.params.";

// section -> its keys, sorted (for the unknown-key messages).
const std::map<std::string, std::set<std::string>>& schema() {
  static const std::map<std::string, std::set<std::string>> s = [] {
    std::map<std::string, std::set<std::string>> m;
    for (const Key& k : keys()) m[k.section].insert(k.name);
    return m;
  }();
  return s;
}

[[noreturn]] void fail(const std::string& source, const std::string& key, const std::string& why) {
  throw ConfigError(fmt::format("{}: {}: {}", source, key, why));
}

// A word a user means as a string (`--set spsa.variant=all`, `--set env.id=CartPole-v1`): letters,
// digits and `_-.+:/` only. Anything else that is not valid TOML (`[1,`, `"abc`) is a typo in the
// value, reported as such rather than passed on as a string for the key to reject.
bool bare_word(const std::string& v) {
  if (v.empty()) return false;
  return std::all_of(v.begin(), v.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || std::strchr("_-.+:/", ch) != nullptr;
  });
}

// "section.key=value": the value is parsed as TOML; a bare word that is not valid TOML
// (for example `--set spsa.variant=all`) is taken as a string, which is what a user means.
// `origin` names the command-line option the assignment came from, for messages.
void apply_override(toml::table& root, const std::string& assignment, const std::string& origin) {
  const auto eq = assignment.find('=');
  const auto dot = assignment.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq)
    throw ConfigError(fmt::format("--set {}: expected section.key=value", assignment));
  const std::string section = assignment.substr(0, dot);
  const std::string key = assignment.substr(dot + 1, eq - dot - 1);
  const std::string value = assignment.substr(eq + 1);
  if (section.empty() || key.empty())
    throw ConfigError(fmt::format("--set {}: expected section.key=value", assignment));
  toml::table parsed{{"v", value}};  // a value that is not TOML may still be a bare word
  // Text toml++ cannot take safely (toml_guard.hpp) is not TOML either.
  if (const std::string text = "v = " + value; !detail::non_ascii_outside_strings(text)) {
    try {
      parsed = toml::parse(text);
    } catch (const toml::parse_error& e) {
      // Digits that TOML refused are an integer too large for it, not a word meant as a string.
      if (value.find_first_not_of("+-0123456789_") == std::string::npos &&
          value.find_first_of("0123456789") != std::string::npos)
        throw ConfigError(fmt::format("{}: {}.{}: {} is out of range: a TOML integer is -2^63 .. 2^63-1", origin,
                                      section, key, value));
      if (!bare_word(value))
        throw ConfigError(fmt::format("{}: {}.{}: the value '{}' is not valid TOML ({}); quote a string as "
                                      "'\"...\"'",
                                      origin, section, key, value, e.description()));
    }
  }
  if (!root.contains(section)) root.insert(section, toml::table{});
  toml::node* s = root.get(section);
  if (!s->is_table()) fail(origin, section, "is not a table");
  // env.params.NAME sets NAME in the [env.params] table (the only nested table of a config).
  if (section == "env" && key.rfind(kParamsPrefix, 0) == 0) {
    const std::string name = key.substr(kParamsPrefix.size());
    if (name.empty()) throw ConfigError(fmt::format("--set {}: expected env.params.NAME=value", assignment));
    toml::table* env = s->as_table();
    if (!env->contains("params")) env->insert("params", toml::table{});
    toml::node* p = env->get("params");
    if (!p->is_table()) fail(origin, "env.params", "is not a table");
    p->as_table()->insert_or_assign(name, *parsed.get("v"));
    return;
  }
  s->as_table()->insert_or_assign(key, *parsed.get("v"));
}

// Where each key's value came from: the last override that set it, else the file.
class Origins {
 public:
  Origins(const std::string& file, const std::vector<std::string>& overrides, const std::vector<std::string>& names)
      : file_(file) {
    for (std::size_t i = 0; i < overrides.size(); ++i) {
      const std::string& o = overrides[i];
      const std::string name = i < names.size() ? names[i] : "--set " + o;
      const auto eq = o.find('=');
      const std::string key = o.substr(0, eq);
      of_key_[key] = name;
      of_section_[key.substr(0, key.find('.'))] = name;
    }
  }
  [[nodiscard]] const std::string& of(const std::string& full_key) const {
    const auto it = of_key_.find(full_key);
    return it == of_key_.end() ? file_ : it->second;
  }
  /// A section that only an override introduced is blamed on it.
  [[nodiscard]] const std::string& of_section(const std::string& section, bool in_file) const {
    const auto it = of_section_.find(section);
    return in_file || it == of_section_.end() ? file_ : it->second;
  }

 private:
  const std::string& file_;
  std::map<std::string, std::string> of_key_, of_section_;
};

std::string join_names(const auto& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + std::string(n);
  return out;
}

std::string suggestion(const std::string& word, const std::vector<std::string>& known) {
  const auto best = closest_name(word, known);
  return best ? fmt::format("did you mean {}? ", *best) : std::string();
}

void check_known_keys(const toml::table& root, const toml::table& file, const Origins& origins) {
  std::vector<std::string> sections, all_keys;
  for (const auto& [name, ks] : schema()) {
    sections.push_back(name);
    for (const auto& k : ks) all_keys.push_back(name + "." + k);
  }
  for (const auto& [k, node] : root) {
    const std::string section(k.str());
    const auto it = schema().find(section);
    const std::string& src = origins.of_section(section, file.contains(section));
    if (it == schema().end())
      fail(src, section, fmt::format("unknown section ({}known: {})", suggestion(section, sections), join_names(sections)));
    if (!node.is_table()) fail(src, section, "must be a table ([" + section + "])");
    for (const auto& [kk, v] : *node.as_table()) {
      const std::string full = section + "." + std::string(kk.str());
      if (full == "env.params") continue;  // read_env_params
      if (!it->second.contains(std::string(kk.str())))
        fail(origins.of(full), full,
             fmt::format("unknown key ({}known in [{}]: {})", suggestion(full, all_keys), section,
                         join_names(it->second)));
    }
  }
}

const toml::node* find(const toml::table& root, const Key& k) {
  const toml::node* s = root.get(k.section);
  return s != nullptr && s->is_table() ? s->as_table()->get(k.name) : nullptr;
}

// [env.params]: a table of numbers, each finite. Whether the environment declares the names is
// checked with the other rules (detail::check_rules), once env.id is known.
void read_env_params(const toml::table& root, Config& c, const Origins& origins) {
  const toml::node* env = root.get("env");
  const toml::node* params = env != nullptr && env->is_table() ? env->as_table()->get("params") : nullptr;
  if (params == nullptr) return;
  if (!params->is_table())
    fail(origins.of("env.params"), "env.params",
         fmt::format("must be a table of numbers ([env.params]), got {}", detail::type_name(*params)));
  for (const auto& [k, v] : *params->as_table()) {
    const std::string name(k.str());
    const std::string full = std::string(kParamsKey) + name;
    double value = 0.0;
    if (const auto* i = v.as_integer()) {
      value = static_cast<double>(i->get());
      if (static_cast<std::int64_t>(value) != i->get() || std::abs(i->get()) > (std::int64_t{1} << 53))
        fail(origins.of(full), full, fmt::format("{} is too large to be a number exactly (at most 2^53)", i->get()));
    } else if (const auto* f = v.as_floating_point()) {
      value = f->get();
    } else {
      fail(origins.of(full), full, fmt::format("must be a number, got {}", detail::type_name(v)));
    }
    if (!std::isfinite(value)) fail(origins.of(full), full, fmt::format("must be finite, got {}", value));
    c.env.params[name] = value;
  }
}

}  // namespace

Config parse_config(const std::string& text, const std::string& source_name,
                    const std::vector<std::string>& overrides, const std::vector<std::string>& override_names) {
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
  const toml::table file = root;
  const Origins origins(source_name, overrides, override_names);
  for (const std::string& o : overrides) apply_override(root, o, origins.of(o.substr(0, o.find('='))));
  check_known_keys(root, file, origins);

  Config c;
  c.source_name = source_name;
  c.source_text = text;
  c.original_text = text;
  c.overrides = overrides;
  for (const Key& k : keys())
    if (const toml::node* n = find(root, k)) k.read(*n, c, origins.of(k.full_name()));
  read_env_params(root, c, origins);
  for (const Key& k : keys()) {
    if (k.applies && !k.applies(c) && find(root, k) != nullptr)
      fail(origins.of(k.full_name()), k.full_name(),
           fmt::format("does not apply to policy.type '{}' (docs/configuration.md lists each type's keys)",
                       detail::enum_name(c.policy.type)));
    if (k.check) k.check(c, origins.of(k.full_name()));
  }
  detail::check_rules(c, [&](const std::string& key) -> const std::string& { return origins.of(key); });
  return c;
}

namespace {

// Reads a config file in full, refusing what cannot be a config: a device or FIFO (it might
// never end or block), more than kMaxConfigBytes (/dev/zero, a log given by mistake), a read
// error (/proc/self/mem) and binary content.
std::string read_config_file(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (st.type() == std::filesystem::file_type::not_found)
    throw ConfigError(fmt::format("{}: config file not found", name));
  if (st.type() == std::filesystem::file_type::directory)
    throw ConfigError(fmt::format("{}: is a directory, not a config file", name));
  if (ec) throw ConfigError(fmt::format("{}: cannot read config file: {}", name, ec.message()));
  if (st.type() != std::filesystem::file_type::regular)
    throw ConfigError(fmt::format("{}: is not a regular file (a device, FIFO or socket), not a config file", name));
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw ConfigError(fmt::format("{}: cannot read config file: {}", name, std::strerror(errno)));
  std::string text;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      throw ConfigError(fmt::format("{}: error while reading config file: {}", name, std::strerror(err)));
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    if (text.size() > kMaxConfigBytes) {
      ::close(fd);
      throw ConfigError(fmt::format("{}: larger than {} bytes (1 MiB), the limit of a config file; is it a config?",
                                    name, kMaxConfigBytes));
    }
  }
  ::close(fd);
  return text;
}

// A run log or other binary file given as --config: say what it is instead of a TOML error.
void check_text(const std::string& text, const std::string& name) {
  if (text.rfind("\x89HDF\r\n\x1a\n", 0) == 0)
    throw ConfigError(fmt::format("{}: is an HDF5 file (a run log?), not a TOML config (`spsarl train --config` "
                                  "takes a run log to run its config again; this needs a TOML file)",
                                  name));
  if (const auto nul = text.find('\0'); nul != std::string::npos)
    throw ConfigError(fmt::format("{}: is not a text file (a NUL byte at offset {}), not a TOML config", name, nul));
}

}  // namespace

Config load_config(const std::filesystem::path& path, const std::vector<std::string>& overrides,
                   const std::vector<std::string>& override_names) {
  const std::string text = read_config_file(path);
  check_text(text, path.string());
  // An empty file is far more often a mistake (a failed copy, the wrong path) than a request for
  // the defaults, which must be asked for explicitly.
  bool empty = false;
  try {
    empty = toml::parse(text, path.string()).empty();
  } catch (const toml::parse_error&) {
    // parse_config reports it with the line and column
  }
  if (empty)
    throw ConfigError(fmt::format("{}: the config file holds no settings (empty, or only comments); to run with "
                                  "every default, write a config with just the line [run]",
                                  path.string()));
  return parse_config(text, path.string(), overrides, override_names);
}

std::optional<std::string> closest_name(std::string_view word, const std::vector<std::string>& candidates) {
  // Optimal string alignment distance: a swap of two neighbours ("trian") counts as one edit.
  auto distance = [](std::string_view a, std::string_view b) {
    std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
    for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i)
      for (std::size_t j = 1; j <= b.size(); ++j) {
        d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
        if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
          d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    return d[a.size()][b.size()];
  };
  std::optional<std::string> best;
  std::size_t best_d = std::min<std::size_t>(2, word.size() / 2) + 1;  // at most 2 edits, fewer for short words
  for (const auto& c : candidates) {
    const std::size_t dist = distance(word, c);
    if (dist < best_d) best = c, best_d = dist;
  }
  return best;
}

Resolved Config::resolved() const {
  Resolved out;
  for (const Key& k : keys()) {
    const auto& listed = k.listed ? k.listed : k.applies;
    if (!listed || listed(*this)) out.emplace_back(k.full_name(), k.format(*this));
  }
  for (const auto& [name, value] : env.params) out.emplace_back(std::string(kParamsKey) + name, fmt::format("{}", value));
  std::sort(out.begin(), out.end());
  return out;
}

std::string Config::hash() const {
  Fnv1a64 h;  // over "key=value\n" lines
  for (const auto& [k, v] : resolved())
    if (std::find(std::begin(kHashFreeKeys), std::end(kHashFreeKeys), k) == std::end(kHashFreeKeys))
      h.add(k).add("=").add(v).add("\n");
  return fmt::format("{:016x}", h.value());
}

std::string Config::resolved_toml() const { return config::resolved_toml(resolved()); }

std::string resolved_toml(const Resolved& r) {
  std::map<std::string, const Key*> by_name;
  for (const Key& k : keys()) by_name[k.full_name()] = &k;
  // Sections in the key table's order (run, env, policy, spsa, baseline), keys sorted within.
  std::vector<std::string> sections;
  std::map<std::string, std::string> body;
  for (const Key& k : keys())
    if (std::find(sections.begin(), sections.end(), k.section) == sections.end()) sections.push_back(k.section);
  for (const auto& [name, value] : r) {
    if (name.rfind(kParamsKey, 0) == 0 && name.size() > kParamsKey.size()) {
      // A dotted key inside [env]: `params.length = 3` is env.params.length.
      body["env"] += fmt::format("params.{} = {}\n", name.substr(kParamsKey.size()), value);
      continue;
    }
    const auto it = by_name.find(name);
    if (it == by_name.end())
      throw ConfigError(fmt::format("resolved config: unknown key '{}' (not a key of spsarl {})", name, kVersion));
    if (const auto literal = it->second->toml(value)) body[it->second->section] += fmt::format("{} = {}\n", it->second->name, *literal);
  }
  std::string out;
  for (const std::string& section : sections) out += fmt::format("{}[{}]\n{}", out.empty() ? "" : "\n", section, body[section]);
  return out;
}

std::vector<KeyDoc> key_reference() {
  const Config defaults;
  std::vector<KeyDoc> out;
  for (const Key& k : keys()) out.push_back({k.full_name(), k.format(defaults), k.meaning});
  return out;
}

std::string key_reference_markdown() {
  std::string md = "| key | default | meaning |\n|---|---|---|\n";
  for (const KeyDoc& d : key_reference()) md += fmt::format("| `{}` | `{}` | {} |\n", d.key, d.default_value, d.meaning);
  return md;
}

std::vector<std::string> diff_resolved(const Resolved& before, const Resolved& after,
                                       std::span<const std::string_view> ignore) {
  std::map<std::string, std::string> a(before.begin(), before.end()), b(after.begin(), after.end());
  std::set<std::string> keys;
  for (const auto& [k, v] : a) keys.insert(k);
  for (const auto& [k, v] : b) keys.insert(k);
  for (const std::string_view k : ignore) keys.erase(std::string(k));
  std::vector<std::string> out;
  for (const auto& k : keys) {
    const auto ia = a.find(k), ib = b.find(k);
    if (ia == a.end()) out.push_back(fmt::format("{}: (not in the checkpoint) -> {}", k, ib->second));
    else if (ib == b.end()) out.push_back(fmt::format("{}: {} -> (unknown key now)", k, ia->second));
    else if (ia->second != ib->second) out.push_back(fmt::format("{}: {} -> {}", k, ia->second, ib->second));
  }
  return out;
}

}  // namespace spsarl::config
