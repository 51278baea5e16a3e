// TOML loading, --set overrides, validation and the resolved view of the run configuration,
// all driven by the key table (keys.cpp).
#include "spsarl/config/config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "keys.hpp"
#include "spsarl/core/hash.hpp"
#include "toml_guard.hpp"
#include "toml_value.hpp"

namespace spsarl::config {

std::string_view to_string(Method m) noexcept { return detail::enum_name(m); }
std::string_view to_string(QInit q) noexcept { return detail::enum_name(q); }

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

std::string join_names(const auto& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + std::string(n);
  return out;
}

void check_known_keys(const toml::table& root, const std::string& source) {
  for (const auto& [k, node] : root) {
    const std::string section(k.str());
    const auto it = schema().find(section);
    if (it == schema().end()) {
      std::vector<std::string> known;
      for (const auto& [name, ks] : schema()) known.push_back(name);
      fail(source, section, fmt::format("unknown section (known: {})", join_names(known)));
    }
    if (!node.is_table()) fail(source, section, "must be a table ([" + section + "])");
    for (const auto& [kk, v] : *node.as_table())
      if (!it->second.contains(std::string(kk.str())))
        fail(source, section + "." + std::string(kk.str()),
             fmt::format("unknown key (known in [{}]: {})", section, join_names(it->second)));
  }
}

const toml::node* find(const toml::table& root, const Key& k) {
  const toml::node* s = root.get(k.section);
  return s != nullptr && s->is_table() ? s->as_table()->get(k.name) : nullptr;
}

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
  for (const Key& k : keys())
    if (const toml::node* n = find(root, k)) k.read(*n, c, source_name);
  for (const Key& k : keys())
    if (k.check) k.check(c, source_name);
  detail::check_rules(c);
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

Resolved Config::resolved() const {
  Resolved out;
  for (const Key& k : keys()) out.emplace_back(k.full_name(), k.format(*this));
  std::sort(out.begin(), out.end());
  return out;
}

std::string Config::hash() const {
  Fnv1a64 h;  // over "key=value\n" lines
  for (const auto& [k, v] : resolved()) h.add(k).add("=").add(v).add("\n");
  return fmt::format("{:016x}", h.value());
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
