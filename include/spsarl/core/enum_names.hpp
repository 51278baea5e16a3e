// The names of an enum's members, as one table per enum. Each enum with names declares, next to
// itself, `inline constexpr EnumNames<E, N> kXNames{...}` and `constexpr const auto& enum_names(E)`
// returning it (found by argument-dependent lookup); its parse and to_string functions, the
// config's reading and writing of the key and every message listing the names use that table, so
// a name is spelled once and every parser accepts exactly the same spellings.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace spsarl::core {

template <class E>
struct EnumName {
  std::string_view name;
  E value;
};

/// The accepted names of an enum's members, in the order messages list them.
template <class E, std::size_t N>
using EnumNames = std::array<EnumName<E>, N>;

/// The member named exactly `name` (case matters), or nothing.
template <class E>
[[nodiscard]] constexpr std::optional<E> find_enum(std::string_view name) noexcept {
  for (const auto& [n, value] : enum_names(E{}))
    if (n == name) return value;
  return std::nullopt;
}

/// The name of `e`, or "?" for a value outside the table.
template <class E>
[[nodiscard]] constexpr std::string_view enum_name(E e) noexcept {
  for (const auto& [name, value] : enum_names(E{}))
    if (value == e) return name;
  return "?";
}

/// Every name, comma separated: "output, all, alternating".
template <class E>
[[nodiscard]] std::string enum_list() {
  std::string list;
  for (const auto& [name, value] : enum_names(E{})) list += (list.empty() ? "" : ", ") + std::string(name);
  return list;
}

/// The member named `name`; otherwise std::invalid_argument "unknown <what> '<name>' (valid: ...)".
template <class E>
[[nodiscard]] E parse_enum(std::string_view name, std::string_view what) {
  if (const std::optional<E> e = find_enum<E>(name)) return *e;
  throw std::invalid_argument("unknown " + std::string(what) + " '" + std::string(name) +
                              "' (valid: " + enum_list<E>() + ")");
}

}  // namespace spsarl::core
