// A pre-parse check of config text, private to src/config: finds non-ASCII characters where
// TOML allows none (outside strings and comments). toml++ 3.3.0 (Debian 12) reaches
// __builtin_unreachable() in is_non_ascii_horizontal_whitespace() for most such characters,
// e.g. U+00E9 or any Greek or Cyrillic letter after a value: undefined behaviour found by
// tests/fuzz/fuzz_config. Rejecting them first gives a clear error and never enters that code.
#pragma once

#include <cstddef>
#include <optional>
#include <string_view>

namespace spsarl::config::detail {

/// 1-based line and column (in code points) of a character.
struct TextPosition {
  std::size_t line = 1;
  std::size_t column = 1;
};

/// The first non-ASCII byte that toml++ would test for whitespace, if any: one outside a string
/// or comment, or right after a backslash (or a line-ending backslash's trimmed whitespace) in
/// a basic string. Strings are recognised as TOML 1.0 spells them (basic, literal, multi-line,
/// escapes) where a key or value starts; a string left open at the end of a line (invalid TOML
/// either way) ends there, so the scan resynchronises.
std::optional<TextPosition> non_ascii_outside_strings(std::string_view text);

}  // namespace spsarl::config::detail
