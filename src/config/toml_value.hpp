// Typed reading and formatting of one TOML value, per C++ type of a config member (private to
// src/config). Every message names the source, the key and the reason.
#pragma once

#include <fmt/format.h>

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <toml++/toml.h>
#include <type_traits>
#include <utility>

#include "spsarl/config/config.hpp"

namespace spsarl::config::detail {

/// Where a value comes from, for messages: "<source>: <key>: <why>".
struct Where {
  const std::string& source;
  std::string_view key;
  [[noreturn]] void fail(const std::string& why) const {
    throw ConfigError(fmt::format("{}: {}: {}", source, key, why));
  }
};

std::string type_name(const toml::node& n);
[[noreturn]] inline void wrong_type(const Where& w, const toml::node& n, const char* want) {
  w.fail(fmt::format("expected {}, got {}", want, type_name(n)));
}

using core::enum_list;
using core::enum_name;

// An enum key's value: a name of the enum's table (core::EnumNames, declared next to the enum).
template <class E>
E parse_enum(const Where& w, const std::string& text) {
  if (const std::optional<E> e = core::find_enum<E>(text)) return *e;
  w.fail(fmt::format("'{}' is not one of: {}", text, enum_list<E>()));
}

/// Value<T>::read(node, where) and Value<T>::format(value) for each member type.
template <class T, class = void>
struct Value;

/// Whether Value<T>'s formatted text needs quoting to be a TOML literal (strings and enum names).
template <class T>
inline constexpr bool kQuotedInToml = std::is_same_v<T, std::string> || std::is_enum_v<T>;

template <>
struct Value<std::string> {
  static std::string read(const toml::node& n, const Where& w) {
    if (!n.is_string()) wrong_type(w, n, "a string");
    return **n.as_string();
  }
  static std::string format(const std::string& v) { return v; }
};

template <>
struct Value<bool> {
  static bool read(const toml::node& n, const Where& w) {
    if (!n.is_boolean()) wrong_type(w, n, "a boolean (true or false)");
    return **n.as_boolean();
  }
  static std::string format(bool v) { return v ? "true" : "false"; }
};

template <>
struct Value<double> {
  static double read(const toml::node& n, const Where& w) {
    if (n.is_integer()) return static_cast<double>(**n.as_integer());
    if (n.is_floating_point()) return **n.as_floating_point();
    wrong_type(w, n, "a number");
  }
  static std::string format(double v) { return fmt::format("{}", v); }  // shortest round-trip form
};

template <class Int>
struct Value<Int, std::enable_if_t<std::is_integral_v<Int> && !std::is_same_v<Int, bool>>> {
  static Int read(const toml::node& n, const Where& w) {
    if (!n.is_integer()) wrong_type(w, n, "an integer");
    const std::int64_t v = **n.as_integer();
    if (std::is_unsigned_v<Int> && v < 0) w.fail("must not be negative");
    if (v < static_cast<std::int64_t>(std::numeric_limits<Int>::min()) ||
        static_cast<std::uint64_t>(v) > static_cast<std::uint64_t>(std::numeric_limits<Int>::max()))
      w.fail(fmt::format("{} is out of range", v));
    return static_cast<Int>(v);
  }
  static std::string format(Int v) { return std::to_string(v); }
};

template <class E>
struct Value<E, std::enable_if_t<std::is_enum_v<E>>> {
  static E read(const toml::node& n, const Where& w) { return parse_enum<E>(w, Value<std::string>::read(n, w)); }
  static std::string format(E v) { return std::string(enum_name(v)); }
};

}  // namespace spsarl::config::detail
