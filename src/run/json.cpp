// The manifest's JSON: nlohmann reads it; the writer below keeps the layout and the escaping that
// manifests have always had (nlohmann's dump() indents every member of a run on its own line, and
// writes \b, \f and \r as short escapes), so a manifest rewritten by this version is the same file.
#include "json.hpp"

#include <fmt/format.h>

#include <cstddef>
#include <stdexcept>

namespace spsarl::run::json {
namespace {

// Deep nesting is refused (the manifest nests three levels): the writer recurses.
constexpr int kMaxDepth = 64;

// The length of the well-formed UTF-8 sequence at s[i] (Unicode, table 3-7), or 0.
std::size_t utf8_length(std::string_view s, std::size_t i) {
  const auto at = [&](std::size_t k) { return i + k < s.size() ? static_cast<unsigned char>(s[i + k]) : 0u; };
  const auto in = [](unsigned c, unsigned lo, unsigned hi) { return c >= lo && c <= hi; };
  const unsigned c = at(0);
  if (c < 0x80) return 1;
  if (in(c, 0xC2, 0xDF)) return in(at(1), 0x80, 0xBF) ? 2 : 0;
  if (in(c, 0xE0, 0xEF)) {
    const unsigned lo = c == 0xE0 ? 0xA0 : 0x80, hi = c == 0xED ? 0x9F : 0xBF;
    return in(at(1), lo, hi) && in(at(2), 0x80, 0xBF) ? 3 : 0;
  }
  if (in(c, 0xF0, 0xF4)) {
    const unsigned lo = c == 0xF0 ? 0x90 : 0x80, hi = c == 0xF4 ? 0x8F : 0xBF;
    return in(at(1), lo, hi) && in(at(2), 0x80, 0xBF) && in(at(3), 0x80, 0xBF) ? 4 : 0;
  }
  return 0;
}

void write_string(std::string& out, const std::string& raw) {
  out += '"';
  for (const char c : as_written(raw)) {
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
  if (v.is_object()) {
    out += '{';
    bool first = true;
    for (const auto& [k, x] : v.items()) {
      out += first ? "" : ", ";
      first = false;
      write_string(out, k);
      out += ": ";
      write_inline(out, x);
    }
    out += '}';
  } else if (v.is_array()) {
    out += '[';
    for (std::size_t i = 0; i < v.size(); ++i) out += i ? ", " : "", write_inline(out, v[i]);
    out += ']';
  } else {
    write_value(out, v, 0);
  }
}

void write_value(std::string& out, const Value& v, int indent) {
  const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
  if (v.is_object()) {
    out += "{\n";
    std::size_t n = 0;
    for (const auto& [k, x] : v.items()) {
      out += pad;
      write_string(out, k);
      out += ": ";
      write_value(out, x, indent + 2);
      out += ++n < v.size() ? ",\n" : "\n";
    }
    out += std::string(static_cast<std::size_t>(indent), ' ') + "}";
  } else if (v.is_array()) {
    out += "[\n";
    for (std::size_t i = 0; i < v.size(); ++i) {
      out += pad;
      write_inline(out, v[i]);
      out += i + 1 < v.size() ? ",\n" : "\n";
    }
    out += std::string(static_cast<std::size_t>(indent), ' ') + "]";
  } else if (v.is_string()) {
    write_string(out, v.get_ref<const std::string&>());
  } else {
    out += v.dump();  // null, true, false, numbers (integers as their digits)
  }
}

// "[json.exception.parse_error.101] parse error at line 1, column 5: syntax error ..." without
// nlohmann's tag, which means nothing to a user.
std::string reason(const nlohmann::json::parse_error& e) {
  const std::string what = e.what();
  const std::string tag = "parse error ";
  const std::size_t at = what.find(tag);
  return at == std::string::npos ? what : what.substr(at + tag.size());
}

}  // namespace

Value parse(std::string_view text) {
  const auto shallow = [](int depth, nlohmann::json::parse_event_t event, Value&) {
    if ((event == nlohmann::json::parse_event_t::object_start || event == nlohmann::json::parse_event_t::array_start) &&
        depth >= kMaxDepth)
      throw std::runtime_error(fmt::format("malformed JSON: nested more than {} levels deep", kMaxDepth));
    return true;
  };
  try {
    // Versions before this one wrote a path's bytes as they were, UTF-8 or not: read as U+FFFD.
    return nlohmann::json::parse(as_written(text), shallow);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error("malformed JSON " + reason(e));
  }
}

std::string write(const Value& value) {
  std::string out;
  write_value(out, value, 0);
  out += '\n';
  return out;
}

std::string as_written(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t n = utf8_length(s, i);
    if (n == 0) {
      out += "\xEF\xBF\xBD";  // U+FFFD REPLACEMENT CHARACTER
      ++i;
    } else {
      out.append(s.substr(i, n));
      i += n;
    }
  }
  return out;
}

}  // namespace spsarl::run::json
