// A small JSON value, reader and writer for the sweep manifest (private to src/run). The
// manifest is the one JSON file spsarl reads, and it reads back only what it wrote, so a
// complete but minimal implementation is enough: no library dependency for one file.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace spsarl::run::json {

struct Value;
using Object = std::map<std::string, Value>;
using Array = std::vector<Value>;

/// A number as its JSON text, so a 64-bit seed survives a read and a write unchanged.
struct Number {
  std::string text;
};

/// null, a boolean, a number, a string, an array or an object (keys sorted when written, so the
/// output is stable).
struct Value {
  std::variant<std::nullptr_t, bool, Number, std::string, Array, Object> v = nullptr;

  Value() = default;
  Value(std::nullptr_t) {}
  Value(bool b) : v(b) {}
  Value(Number n) : v(std::move(n)) {}
  Value(int i) : v(Number{std::to_string(i)}) {}
  Value(std::int64_t i) : v(Number{std::to_string(i)}) {}
  Value(std::uint64_t i) : v(Number{std::to_string(i)}) {}
  Value(std::string s) : v(std::move(s)) {}
  Value(const char* s) : v(std::string(s)) {}
  Value(Array a) : v(std::move(a)) {}
  Value(Object o) : v(std::move(o)) {}

  [[nodiscard]] const Object* object() const { return std::get_if<Object>(&v); }
  [[nodiscard]] Object* object() { return std::get_if<Object>(&v); }
  [[nodiscard]] const Array* array() const { return std::get_if<Array>(&v); }
  [[nodiscard]] Array* array() { return std::get_if<Array>(&v); }
  [[nodiscard]] const std::string* string() const { return std::get_if<std::string>(&v); }
  [[nodiscard]] const Number* number() const { return std::get_if<Number>(&v); }
};

/// Parses a whole document; throws std::runtime_error saying where it is malformed.
Value parse(std::string_view text);
/// Two-space indented JSON; arrays of objects have one object per line, so a manifest of many
/// runs stays readable and diff-able.
std::string write(const Value& value);

}  // namespace spsarl::run::json
