// The pre-parse check of config text (see toml_guard.hpp).
#include "toml_guard.hpp"

#include <vector>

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
        in_token_ = false;
        // A new line starts a key, unless an array or inline table is still open.
        if (nesting_.empty()) value_next_ = false;
        else if (nesting_.back() == '[') value_next_ = true;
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

  // Outside strings and comments. toml++ looks ahead over a bare value (a number, a bool, a
  // date) up to a value terminator with is_whitespace(), across '=' and quotes: in `5_='é'`
  // the quote opens no string. So quotes open strings only between tokens, and a bare token
  // ends where toml++ ends it: a value at whitespace , ] } #, a key at any non-key character.
  void bare(char c) {
    if (in_token_) {
      const bool ends = token_is_value_ ? (c == ' ' || c == '\t' || c == '\r' || c == ',' || c == ']' || c == '}' ||
                                           c == '#')
                                        : !key_char(c);
      if (!ends) return;
      in_token_ = false;
    }
    const char top = nesting_.empty() ? '\0' : nesting_.back();
    switch (c) {
      case ' ': case '\t': case '\r': break;
      case '#': span_ = Span::kComment; break;
      case '"': case '\'': {
        const bool multi = quote_run(t_, i_, c) >= 3;
        span_ = c == '"' ? (multi ? Span::kMultiBasic : Span::kBasic) : (multi ? Span::kMultiLiteral : Span::kLiteral);
        if (multi) advance(2);
        break;
      }
      case '=': value_next_ = true; break;
      case '[':  // an array where a value is due; else a table header of keys
        if (value_next_) nesting_.push_back('[');
        break;
      case '{':
        if (value_next_) nesting_.push_back('{');
        value_next_ = false;
        break;
      case ',': value_next_ = top == '['; break;
      case ']': case '}':
        if (!nesting_.empty() && top == (c == ']' ? '[' : '{')) nesting_.pop_back();
        value_next_ = false;
        break;
      case '.': break;
      default:  // a bare key or value starts
        in_token_ = true;
        token_is_value_ = value_next_;
        value_next_ = false;
    }
  }

  static bool key_char(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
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
    value_next_ = false;
  }

  std::string_view t_;
  std::size_t i_ = 0;
  Span span_ = Span::kBare;
  std::vector<char> nesting_;  // the open arrays '[' and inline tables '{' of values
  bool value_next_ = false;    // the next token is a value (after '=', or in an array)
  bool in_token_ = false;      // inside a bare key or value
  bool token_is_value_ = false;
};

}  // namespace

std::optional<TextPosition> non_ascii_outside_strings(std::string_view text) { return Scan(text).run(); }

}  // namespace spsarl::config::detail
