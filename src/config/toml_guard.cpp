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

bool non_ascii(char c) { return static_cast<unsigned char>(c) >= 0x80; }

// The scanner: a cursor over the text that keeps the line and column of the current byte.
class Scan {
 public:
  explicit Scan(std::string_view t) : t_(t) {}

  std::optional<TextPosition> run() {
    for (; i_ < t_.size(); advance(1)) {
      const char c = t_[i_];
      if (c == '\n') {
        // Comments end here; so do single-line strings (unterminated: toml++ reports it).
        if (span_ == Span::kComment || span_ == Span::kBasic || span_ == Span::kLiteral) span_ = Span::kBare;
        token_start_ = true;
        continue;
      }
      if (span_ == Span::kBare) {
        if (non_ascii(c)) return position();
        bare(c);
      } else if (span_ != Span::kComment && in_string(c)) {
        return position();
      }
    }
    return std::nullopt;
  }

 private:
  void advance(std::size_t n) { i_ += n; }

  // Line and column (in code points: UTF-8 continuation bytes are not characters) of byte i_.
  TextPosition position() const {
    TextPosition p;
    for (std::size_t k = 0; k < i_; ++k) {
      if (t_[k] == '\n') {
        ++p.line;
        p.column = 1;
      } else if ((static_cast<unsigned char>(t_[k]) & 0xC0) != 0x80) {
        ++p.column;
      }
    }
    return p;
  }

  // Outside strings. A quote opens a string only where a key or value starts: toml++ scans a
  // bare value up to its end with is_whitespace(), so `5_'é` is all one (bad) bare token.
  void bare(char c) {
    if (c == '#') {
      span_ = Span::kComment;
    } else if ((c == '"' || c == '\'') && token_start_) {
      const bool multi = quote_run(t_, i_, c) >= 3;
      span_ = c == '"' ? (multi ? Span::kMultiBasic : Span::kBasic) : (multi ? Span::kMultiLiteral : Span::kLiteral);
      if (multi) advance(2);
    } else if (c != ' ' && c != '\t' && c != '\r') {
      token_start_ = c == '=' || c == '[' || c == '{' || c == ',' || c == '.';
    }
  }

  // Inside a string; true if toml++ would test a non-ASCII character here for whitespace.
  bool in_string(char c) {
    const bool basic = span_ == Span::kBasic || span_ == Span::kMultiBasic;
    const bool multi = span_ == Span::kMultiBasic || span_ == Span::kMultiLiteral;
    if (basic && c == '\\') return escape();
    const char q = basic ? '"' : '\'';
    if (c != q) return false;
    if (!multi) {
      close();
      return false;
    }
    // A multi-line string closes with three quotes, and may end in up to two more.
    const std::size_t run = quote_run(t_, i_, q);
    if (run >= 3) {
      advance((run > 5 ? 5 : run) - 1);
      close();
    } else {
      advance(run - 1);
    }
    return false;
  }

  // At a backslash in a basic string. toml++ tests the escaped character, and after a
  // line-ending backslash every character it trims, with is_whitespace(): a non-ASCII one
  // there is refused too (an invalid escape, or valid but rare TOML).
  bool escape() {
    if (i_ + 1 >= t_.size()) return false;
    const char e = t_[i_ + 1];
    if (non_ascii(e)) {
      advance(1);
      return true;
    }
    if (e != ' ' && e != '\t' && e != '\r' && e != '\n') {
      advance(1);  // an ordinary escape: the next byte cannot close the string
      return false;
    }
    std::size_t k = i_ + 1;
    while (k < t_.size() && (t_[k] == ' ' || t_[k] == '\t' || t_[k] == '\r' || t_[k] == '\n')) ++k;
    if (k < t_.size() && non_ascii(t_[k])) {
      advance(k - i_);
      return true;
    }
    return false;
  }

  void close() {
    span_ = Span::kBare;
    token_start_ = false;
  }

  std::string_view t_;
  std::size_t i_ = 0;
  Span span_ = Span::kBare;
  bool token_start_ = true;  // at the start of a line, or after = [ { , .
};

}  // namespace

std::optional<TextPosition> non_ascii_outside_strings(std::string_view text) { return Scan(text).run(); }

}  // namespace spsarl::config::detail
