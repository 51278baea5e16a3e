// JSON reading and writing for the sweep manifest (RFC 8259; \u escapes decoded to UTF-8).
#include "json.hpp"

#include <fmt/format.h>

#include <charconv>
#include <stdexcept>

namespace spsarl::run::json {
namespace {

class Reader {
 public:
  explicit Reader(std::string_view text) : s_(text) {}

  Value document() {
    Value v = value(0);
    skip_space();
    if (i_ != s_.size()) fail("text after the end of the document");
    return v;
  }

 private:
  // Deep nesting is refused rather than recursed into (the manifest nests three levels).
  static constexpr int kMaxDepth = 64;

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(fmt::format("malformed JSON at byte {}: {}", i_, what));
  }
  void skip_space() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r'))
      ++i_;
  }
  bool eat(char c) {
    skip_space();
    if (i_ < s_.size() && s_[i_] == c) return ++i_, true;
    return false;
  }
  void expect(char c) {
    if (!eat(c)) fail(fmt::format("expected '{}'", c));
  }
  bool word(std::string_view w) {
    if (s_.substr(i_, w.size()) != w) return false;
    i_ += w.size();
    return true;
  }

  Value value(int depth) {
    if (depth > kMaxDepth) fail("nested too deeply");
    skip_space();
    if (i_ >= s_.size()) fail("unexpected end");
    const char c = s_[i_];
    if (c == '{') return object(depth);
    if (c == '[') return array(depth);
    if (c == '"') return string();
    if (word("true")) return true;
    if (word("false")) return false;
    if (word("null")) return nullptr;
    return number();
  }

  Value object(int depth) {
    expect('{');
    Object o;
    if (eat('}')) return o;
    do {
      skip_space();
      std::string key = string();
      expect(':');
      o[std::move(key)] = value(depth + 1);
    } while (eat(','));
    expect('}');
    return o;
  }

  Value array(int depth) {
    expect('[');
    Array a;
    if (eat(']')) return a;
    do a.push_back(value(depth + 1));
    while (eat(','));
    expect(']');
    return a;
  }

  Value number() {
    const std::size_t start = i_;
    while (i_ < s_.size() &&
           std::string_view("+-0123456789.eE").find(s_[i_]) != std::string_view::npos)
      ++i_;
    double d = 0;
    const auto [ptr, ec] = std::from_chars(s_.data() + start, s_.data() + i_, d);
    if (start == i_ || ec != std::errc() || ptr != s_.data() + i_) fail("not a value");
    return Value(Number{std::string(s_.substr(start, i_ - start))});
  }

  unsigned hex4() {
    if (i_ + 4 > s_.size()) fail("short \\u escape");
    unsigned u = 0;
    const auto [ptr, ec] = std::from_chars(s_.data() + i_, s_.data() + i_ + 4, u, 16);
    if (ec != std::errc() || ptr != s_.data() + i_ + 4) fail("bad \\u escape");
    i_ += 4;
    return u;
  }

  static void append_utf8(std::string& out, unsigned cp) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  void escape(std::string& out) {
    if (i_ >= s_.size()) fail("unterminated string");
    const char e = s_[i_++];
    switch (e) {
      case '"':
      case '\\':
      case '/':
        out += e;
        return;
      case 'b':
        out += '\b';
        return;
      case 'f':
        out += '\f';
        return;
      case 'n':
        out += '\n';
        return;
      case 'r':
        out += '\r';
        return;
      case 't':
        out += '\t';
        return;
      case 'u': {
        unsigned cp = hex4();
        if (cp >= 0xD800 && cp < 0xDC00 && word("\\u"))
          cp = 0x10000 + ((cp - 0xD800) << 10) + (hex4() - 0xDC00);
        append_utf8(out, cp);
        return;
      }
      default:
        fail("bad escape");
    }
  }

  std::string string() {
    if (i_ >= s_.size() || s_[i_] != '"') fail("expected a string");
    ++i_;
    std::string out;
    while (true) {
      if (i_ >= s_.size()) fail("unterminated string");
      const char c = s_[i_++];
      if (c == '"') return out;
      if (c == '\\')
        escape(out);
      else
        out += c;
    }
  }

  std::string_view s_;
  std::size_t i_ = 0;
};

void write_string(std::string& out, const std::string& s) {
  out += '"';
  for (const char c : s) {
    if (c == '"' || c == '\\')
      out += '\\', out += c;
    else if (c == '\n')
      out += "\\n";
    else if (c == '\t')
      out += "\\t";
    else if (static_cast<unsigned char>(c) < 0x20)
      out += fmt::format("\\u{:04x}", static_cast<unsigned>(c));
    else
      out += c;
  }
  out += '"';
}

void write_value(std::string& out, const Value& v, int indent);

// An array of objects gets one object per line; anything else inside it is written inline.
void write_inline(std::string& out, const Value& v) {
  if (const Object* o = v.object()) {
    out += '{';
    bool first = true;
    for (const auto& [k, x] : *o) {
      out += first ? "" : ", ";
      first = false;
      write_string(out, k);
      out += ": ";
      write_inline(out, x);
    }
    out += '}';
  } else if (const Array* a = v.array()) {
    out += '[';
    for (std::size_t i = 0; i < a->size(); ++i) out += i ? ", " : "", write_inline(out, (*a)[i]);
    out += ']';
  } else {
    write_value(out, v, 0);
  }
}

void write_value(std::string& out, const Value& v, int indent) {
  const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
  if (const Object* o = v.object()) {
    out += "{\n";
    std::size_t n = 0;
    for (const auto& [k, x] : *o) {
      out += pad;
      write_string(out, k);
      out += ": ";
      write_value(out, x, indent + 2);
      out += ++n < o->size() ? ",\n" : "\n";
    }
    out += std::string(static_cast<std::size_t>(indent), ' ') + "}";
  } else if (const Array* a = v.array()) {
    out += "[\n";
    for (std::size_t i = 0; i < a->size(); ++i) {
      out += pad;
      write_inline(out, (*a)[i]);
      out += i + 1 < a->size() ? ",\n" : "\n";
    }
    out += std::string(static_cast<std::size_t>(indent), ' ') + "]";
  } else if (const auto* s = v.string()) {
    write_string(out, *s);
  } else if (const auto* d = v.number()) {
    out += d->text;
  } else if (const auto* b = std::get_if<bool>(&v.v)) {
    out += *b ? "true" : "false";
  } else {
    out += "null";
  }
}

}  // namespace

Value parse(std::string_view text) { return Reader(text).document(); }

std::string write(const Value& value) {
  std::string out;
  write_value(out, value, 0);
  out += '\n';
  return out;
}

}  // namespace spsarl::run::json
