// The sweep manifest's JSON (private to src/run): nlohmann::json values, read by nlohmann and
// written in the manifest's own layout, which nlohmann's dump() has no setting for (one run per
// line) and which users' scripts and committed manifests already hold byte for byte.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace spsarl::run::json {

/// Objects keep their keys in a std::map, so they are written sorted and the output is stable.
using Value = nlohmann::json;

/// Parses a whole document, bytes that are not UTF-8 read as U+FFFD (as as_written() writes
/// them); throws std::runtime_error ("malformed JSON at line L, column C: what") for bad syntax
/// or nesting deeper than 64.
Value parse(std::string_view text);

/// Two-space indented JSON; arrays of objects have one object per line, so a manifest of many
/// runs stays readable and diff-able. Numbers are written as nlohmann reads them back, integers
/// as their digits.
std::string write(const Value& value);

/// `s` as it reads back from a written document: the same, unless it is not UTF-8 (a file path
/// may be any bytes), where each byte that is not part of a well-formed sequence becomes U+FFFD,
/// because JSON text must be UTF-8 to be read at all.
std::string as_written(std::string_view s);

}  // namespace spsarl::run::json
