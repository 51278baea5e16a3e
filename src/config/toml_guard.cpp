// The pre-parse check of config text (see toml_guard.hpp).
#include "toml_guard.hpp"

namespace spsarl::config::detail {
namespace {

enum class Span { kBare, kComment, kBasic, kLiteral, kMultiBasic, kMultiLiteral };

// Length of the run of `q` quotes at `i`.
std::size_t quote_run(std::string_view t, std::size_t i, char q) {
  std::size_t n = 0;
  while (i + n < t.size() && t[i + n] == q) ++n;
  return n;
}

}  // namespace

std::optional<TextPosition> non_ascii_outside_strings(std::string_view t) {
  Span span = Span::kBare;
  TextPosition pos;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const char c = t[i];
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\n') {
      ++pos.line;
      pos.column = 1;
      // Comments end here; so do single-line strings (unterminated: toml++ reports it).
      if (span == Span::kComment || span == Span::kBasic || span == Span::kLiteral) span = Span::kBare;
      continue;
    }
    if ((byte & 0xC0) != 0x80) ++pos.column;  // UTF-8 continuation bytes are not characters
    switch (span) {
      case Span::kBare:
        if (byte >= 0x80) {
          --pos.column;
          return pos;
        }
        if (c == '#') span = Span::kComment;
        if (c == '"' || c == '\'') {
          const bool multi = quote_run(t, i, c) >= 3;
          span = c == '"' ? (multi ? Span::kMultiBasic : Span::kBasic) : (multi ? Span::kMultiLiteral : Span::kLiteral);
          if (multi) i += 2, pos.column += 2;
        }
        break;
      case Span::kComment:
        break;
      case Span::kBasic:
      case Span::kMultiBasic:
        if (c == '\\') {  // an escape: the next byte cannot close the string
          if (i + 1 < t.size() && t[i + 1] != '\n') ++i, ++pos.column;
          break;
        }
        [[fallthrough]];
      case Span::kLiteral:
      case Span::kMultiLiteral: {
        const bool multi = span == Span::kMultiBasic || span == Span::kMultiLiteral;
        const char q = (span == Span::kBasic || span == Span::kMultiBasic) ? '"' : '\'';
        if (c != q) break;
        if (!multi) {
          span = Span::kBare;
          break;
        }
        // A multi-line string closes with three quotes, and may end in up to two more.
        const std::size_t run = quote_run(t, i, q);
        if (run < 3) {
          i += run - 1, pos.column += run - 1;
          break;
        }
        const std::size_t used = run > 5 ? 5 : run;
        i += used - 1, pos.column += used - 1;
        span = Span::kBare;
        break;
      }
    }
  }
  return std::nullopt;
}

}  // namespace spsarl::config::detail
